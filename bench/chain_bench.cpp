// Per-evaluation cost of the N-link swimmer against the number of links, for the recursive
// formulation (models/nlink/nlink_swimmer.hpp, the plugin's) and the dense one it replaced
// (models/nlink/nlink_dense.hpp): rhs, f + df/dz, and continuation's request
// f + df/dz + df/domega + df/dt, called on the swimmer class directly (no plugin interface).
//
//   chain_bench [--links 3,6,12,24,48,96] [--formulation recursive,dense] [--calls K]
//               [--request rhs|jacobian|continuation]
//
// Prints CPU ns per call, the median of 11 batches; with --request, one batch of K calls of that
// request alone and nothing else (for callgrind). For load-independent numbers run it under
// callgrind and count only the calls (the batches are in run_calls, kept out of line):
//   valgrind --tool=callgrind --toggle-collect='*run_calls*' build/bench/chain_bench --links 48
//       --formulation recursive --calls 200 --request jacobian   (one line)
// and divide the instructions of each run_calls by its calls (docs/benchmarks.md, "Long chains").
#include "bench/bench_options.hpp"
#include "models/nlink/nlink_dense.hpp"
#include "models/nlink/nlink_swimmer.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

enum class Request { rhs, state_jacobian, continuation };
const char* request_name(Request r) {
  switch (r) {
    case Request::rhs: return "rhs";
    case Request::state_jacobian: return "f+df/dz";
    case Request::continuation: return "f+df/dz+df/domega+df/dt";
  }
  return "";
}

struct Work {
  double t;
  Eigen::VectorXd z, p, f, column, dfdt;
  Eigen::MatrixXd dfdz;
};

// K calls at a moving point (a cache keyed on the state must not make the numbers look better).
template <class Swimmer>
__attribute__((noinline)) void run_calls(const Swimmer& s, Request request, Work& w, int calls) {
  for (int i = 0; i < calls; ++i) {
    w.t += 1e-7;
    w.z[0] += 1e-9;
    switch (request) {
      case Request::rhs: s.rhs(w.t, w.z.data(), w.p.data(), w.f.data()); break;
      case Request::state_jacobian:
        s.evaluate(w.t, w.z.data(), w.p.data(), w.f.data(), w.dfdz.data(), -1, nullptr, nullptr);
        break;
      case Request::continuation:
        s.evaluate(w.t, w.z.data(), w.p.data(), w.f.data(), w.dfdz.data(), 0, w.column.data(), w.dfdt.data());
        break;
    }
  }
}

template <class Swimmer>
double median_ns(const Swimmer& s, Request request, Work& w, int calls) {
  std::vector<double> ns;
  for (int batch = 0; batch < 11; ++batch) {
    const double start = cpu_seconds();
    run_calls(s, request, w, calls);
    ns.push_back(1e9 * (cpu_seconds() - start) / calls);
  }
  std::nth_element(ns.begin(), ns.begin() + 5, ns.end());
  return ns[5];
}

Work work_for(int links) {
  const int J = links - 1;
  const swimcont::nlink::ParameterLayout at{J};
  Work w{0.3, Eigen::VectorXd::LinSpaced(J, -0.4, 0.5), Eigen::VectorXd::Zero(at.count()), Eigen::VectorXd(J),
         Eigen::VectorXd(J), Eigen::VectorXd(J), Eigen::MatrixXd(J, J)};
  w.p[at.omega] = 1.0;
  w.p[at.drag_ratio] = 2.0;
  for (int j = 0; j < J; ++j) {
    w.p[at.amplitude(j)] = 0.5;
    w.p[at.stiffness(j)] = 1.0;
  }
  return w;
}

int only_request = -1;

template <class Swimmer>
void bench(const char* formulation, int links, int calls) {
  const Swimmer s(links, 1);  // body link 1, as the links benchmark of continuation_bench
  Work w = work_for(links);
  if (only_request >= 0) {
    run_calls(s, static_cast<Request>(only_request), w, calls);
    return;
  }
  // Fewer calls for the slow ones, so that every row takes about the same time.
  const int scaled = std::max(5, calls / std::max(1, links * links / 36));
  std::printf("| %d | %s |", links, formulation);
  for (Request r : {Request::rhs, Request::state_jacobian, Request::continuation})
    std::printf(" %.0f |", median_ns(s, r, w, r == Request::rhs ? calls : scaled));
  std::printf("\n");
  std::fflush(stdout);
}

using swimcont::bench::split;

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> links{3, 6, 12, 24, 48, 96};
  std::vector<std::string> formulations{"recursive", "dense"};
  int calls = 20000;
  int only = -1;  // --request: the index of one Request
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--links") {
      links.clear();
      for (const auto& item : split(value)) links.push_back(std::atoi(item.c_str()));
    } else if (key == "--formulation") {
      formulations = split(value);
    } else if (key == "--request") {
      only = value == "rhs" ? 0 : value == "jacobian" ? 1 : value == "continuation" ? 2 : -2;
      if (only == -2) {
        std::fprintf(stderr, "chain_bench: unknown request %s (rhs, jacobian, continuation)\n", value.c_str());
        return 2;
      }
    } else if (key == "--calls") {
      calls = std::atoi(value.c_str());
    } else {
      std::fprintf(stderr, "chain_bench: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  only_request = only;
  if (only < 0) std::printf("| N | formulation | CPU ns: %s | %s | %s |\n|---|---|---|---|---|\n", request_name(Request::rhs),
              request_name(Request::state_jacobian), request_name(Request::continuation));
  using swimcont::nlink::NLinkSwimmer;
  using swimcont::nlink::DenseNLinkSwimmer;
  for (int n : links)
    for (const auto& formulation : formulations) {
      // The plugin's instances: fixed sizes for 3 and 6 links (nlink_plugin.cpp), dynamic otherwise.
      if (formulation == "recursive") {
        if (n == 3) bench<NLinkSwimmer<3>>("recursive", n, calls);
        else if (n == 6) bench<NLinkSwimmer<6>>("recursive", n, calls);
        else bench<NLinkSwimmer<>>("recursive", n, calls);
      } else if (formulation == "dense") {
        if (n == 3) bench<DenseNLinkSwimmer<3>>("dense", n, calls);
        else if (n == 6) bench<DenseNLinkSwimmer<6>>("dense", n, calls);
        else bench<DenseNLinkSwimmer<>>("dense", n, calls);
      } else {
        std::fprintf(stderr, "chain_bench: unknown formulation %s (recursive, dense)\n", formulation.c_str());
        return 2;
      }
    }
  return 0;
}

// The cost of one model evaluation through the plugin interface (Model, core/model.hpp), as
// collocation pays it at every collocation point: the state Jacobian, the combined evaluation
// (f, df/dz, one df/dp column, df/dt: the continuation case) and the full df/dp, for nlink
// (analytic Jacobians), duffing (the SDK's automatic differentiation), and the magnetic swimmer
// by the SDK's automatic differentiation (fixed-size derivatives at N = 3, run-time sized at
// N = 4) against its hand-written Jacobians (bench/magnetic_jacobian.hpp, called directly).
// Median over batches.
// Run: build/bench/model_evaluation_bench   (results: docs/benchmarks.md, "SDK derivatives")
// One kernel, for instruction counts (valgrind --tool=callgrind; the difference of two call
// counts cancels the set-up):  build/bench/model_evaluation_bench --kernel NAME --calls K
// with NAME one of the rows printed by --list (bench/callgrind_per_call.sh does both runs).
#include "bench/magnetic_jacobian.hpp"
#include "core/plugin_loader.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using swimcont::Model;

double median_ns(const std::function<void()>& call) {
  constexpr int kBatches = 21, kCalls = 20000;
  std::vector<double> ns;
  for (int b = 0; b < kBatches; ++b) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; ++i) call();
    const auto stop = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / kCalls);
  }
  std::nth_element(ns.begin(), ns.begin() + kBatches / 2, ns.end());
  return ns[kBatches / 2];
}

// One evaluation point and the four requests on it, for a model or a hand-written evaluation.
struct Point {
  Eigen::VectorXd z, p;
  double t = 0.3;
  int omega = 0;
  // A moving point: a cache keyed on the state must not make the numbers look better.
  void step() {
    t += 1e-7;
    z[0] += 1e-9;
  }
};

Point point_for(const Model& m) {
  Point x;
  x.p = m.default_parameters();
  for (int i = 0; i < m.parameter_count(); ++i)
    if (m.parameters()[i].name.rfind("A_", 0) == 0) x.p[i] = 0.5;
  x.z = Eigen::VectorXd::LinSpaced(m.state_dimension(), -0.4, 0.5);
  x.omega = m.frequency_parameter();
  return x;
}

// The requests as callables: rhs, df/dz, the continuation request, the full request; and the
// observables alone (the orbit measures' request; --kernel only, models only).
struct Requests {
  std::function<void()> rhs, dfdz, continuation, full, observables;
};

Requests model_requests(const Model& m, Point& x) {
  const int n = m.state_dimension(), np = m.parameter_count();
  auto buffers = std::make_shared<std::vector<double>>(n + n * n + n * np + 2 * n + m.observable_count());
  double* f = buffers->data();
  double* J = f + n;
  double* P = J + n * n;
  double* column = P + n * np;
  double* T = column + n;
  double* g = T + n;
  return {[&m, &x, f, buffers] { x.step(); m.rhs(x.t, x.z.data(), x.p.data(), f); },
          [&m, &x, J] { x.step(); m.jacobian_state(x.t, x.z.data(), x.p.data(), J); },
          [&m, &x, f, J, column, T] {
            x.step();
            m.evaluate(x.t, x.z.data(), x.p.data(), f, J, x.omega, column, T);
          },
          [&m, &x, f, J, P, T] { x.step(); m.evaluate(x.t, x.z.data(), x.p.data(), f, J, P, T); },
          [&m, &x, g] { x.step(); m.observables(x.t, x.z.data(), x.p.data(), g); }};
}

// The hand-written magnetic evaluation, asked the same four requests.
template <int N>
Requests hand_written_requests(const swimcont::magnetic::HandWrittenJacobian<N>& h, Point& x) {
  constexpr int np = swimcont::magnetic::HandWrittenJacobian<N>::kParameters;
  auto buffers = std::make_shared<std::vector<double>>(N + N * N + N * np + 2 * N);
  double* f = buffers->data();
  double* J = f + N;
  double* P = J + N * N;
  double* column = P + N * np;
  double* T = column + N;
  return {[&h, &x, f, buffers] { x.step(); h.evaluate(x.t, x.z.data(), x.p.data(), f, nullptr, nullptr, nullptr); },
          [&h, &x, J] { x.step(); h.evaluate(x.t, x.z.data(), x.p.data(), nullptr, J, nullptr, nullptr); },
          [&h, &x, f, J, column, T] {
            x.step();
            h.evaluate(x.t, x.z.data(), x.p.data(), f, J, x.omega, column, T);
          },
          [&h, &x, f, J, P, T] { x.step(); h.evaluate(x.t, x.z.data(), x.p.data(), f, J, P, T); },
          {}};  // no observables
}

void print_row(const char* label, const Requests& r) {
  const double rhs = median_ns(r.rhs), jac = median_ns(r.dfdz), cont = median_ns(r.continuation),
               full = median_ns(r.full);
  std::printf("%-22s rhs %8.1f ns   df/dz %8.1f ns   f+df/dz+column+df/dt %8.1f ns   f+df/dz+df/dp+df/dt %8.1f ns\n",
              label, rhs, jac, cont, full);
}

}  // namespace

int main(int argc, char** argv) {
  swimcont::PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  const auto nlink2 = swimcont::PluginLoader::instantiate(loader.open("nlink"), {{"links", 2}});
  const auto nlink3 = swimcont::PluginLoader::instantiate(loader.open("nlink"), {{"links", 3}});
  const auto magnetic3 = swimcont::PluginLoader::instantiate(loader.open("magnetic"), {{"links", 3}});
  const auto magnetic4 = swimcont::PluginLoader::instantiate(loader.open("magnetic"), {{"links", 4}});
  const swimcont::magnetic::HandWrittenJacobian<3> hand3;
  const swimcont::magnetic::HandWrittenJacobian<4> hand4;
  Point xn2 = point_for(*nlink2), xn = point_for(*nlink3), x3 = point_for(*magnetic3), x4 = point_for(*magnetic4);
  const std::map<std::string, Requests> kernels = {
      {"nlink_N2", model_requests(*nlink2, xn2)},
      {"nlink_N3", model_requests(*nlink3, xn)},
      {"magnetic_ad_N3", model_requests(*magnetic3, x3)},
      {"magnetic_hand_N3", hand_written_requests(hand3, x3)},
      {"magnetic_ad_N4", model_requests(*magnetic4, x4)},
      {"magnetic_hand_N4", hand_written_requests(hand4, x4)}};

  if (argc >= 2 && std::strcmp(argv[1], "--list") == 0) {
    for (const auto& [name, requests] : kernels) {
      for (const char* request : {"rhs", "dfdz", "continuation", "full"}) std::printf("%s_%s\n", name.c_str(), request);
      if (requests.observables) std::printf("%s_observables\n", name.c_str());
    }
    return 0;
  }
  if (argc == 5 && std::strcmp(argv[1], "--kernel") == 0 && std::strcmp(argv[3], "--calls") == 0) {
    const std::string kernel = argv[2];
    const long calls = std::stol(argv[4]);
    for (const auto& [name, r] : kernels)
      for (const auto& [request, call] : {std::pair{"rhs", &r.rhs}, {"dfdz", &r.dfdz},
                                           {"continuation", &r.continuation}, {"full", &r.full},
                                           {"observables", &r.observables}})
        if (kernel == name + "_" + request && *call) {
          for (long i = 0; i < calls; ++i) (*call)();
          return 0;
        }
    std::fprintf(stderr, "unknown kernel %s (see --list)\n", kernel.c_str());
    return 2;
  }

  for (int links : {3, 6}) {
    const auto m = swimcont::PluginLoader::instantiate(loader.open("nlink"), {{"links", links}});
    Point x = point_for(*m);
    const std::string label = "nlink N=" + std::to_string(links);
    print_row(label.c_str(), model_requests(*m, x));
  }
  const auto duffing = swimcont::PluginLoader::instantiate(loader.open("duffing"), {});
  Point xd = point_for(*duffing);
  print_row("duffing (AD)", model_requests(*duffing, xd));
  print_row("magnetic N=3 (AD)", kernels.at("magnetic_ad_N3"));
  print_row("magnetic N=3 (hand)", kernels.at("magnetic_hand_N3"));
  print_row("magnetic N=4 (AD)", kernels.at("magnetic_ad_N4"));
  print_row("magnetic N=4 (hand)", kernels.at("magnetic_hand_N4"));
  return 0;
}

// The cost of one model evaluation through the plugin interface (Model, core/model.hpp), as
// collocation pays it at every collocation point: the nlink swimmer's state Jacobian, its
// combined evaluation (f, df/dz, one df/dp column, df/dt, the continuation case) and the full
// df/dp, and the same for the SDK's automatic differentiation on duffing. Median over batches.
// Run: build/bench/model_evaluation_bench   (results: docs/plugin-guide.md, "The one evaluation")
#include "core/plugin_loader.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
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

void bench(const char* label, const Model& m) {
  const int n = m.state_dimension(), np = m.parameter_count();
  Eigen::VectorXd p = m.default_parameters();
  for (int i = 0; i < np; ++i)
    if (m.parameters()[i].name.rfind("A_", 0) == 0) p[i] = 0.5;
  Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(n, -0.4, 0.5);
  std::vector<double> f(n), J(n * n), P(n * np), column(n), T(n);
  double t = 0.3;
  const int omega = m.frequency_parameter();
  // A moving point: a cache keyed on the state must not make the numbers look better.
  auto step = [&] {
    t += 1e-7;
    z[0] += 1e-9;
  };
  const double jac = median_ns([&] { step(); m.jacobian_state(t, z.data(), p.data(), J.data()); });
  const double cont = median_ns([&] {
    step();
    m.evaluate(t, z.data(), p.data(), f.data(), J.data(), omega, column.data(), T.data());
  });
  const double full = median_ns([&] {
    step();
    m.evaluate(t, z.data(), p.data(), f.data(), J.data(), P.data(), T.data());
  });
  const double rhs = median_ns([&] { step(); m.rhs(t, z.data(), p.data(), f.data()); });
  std::printf("%-14s rhs %8.1f ns   df/dz %8.1f ns   f+df/dz+column+df/dt %8.1f ns   f+df/dz+df/dp+df/dt %8.1f ns\n",
              label, rhs, jac, cont, full);
}

}  // namespace

int main() {
  swimcont::PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  for (int links : {3, 6}) {
    const auto m = swimcont::PluginLoader::instantiate(loader.open("nlink"), {{"links", links}});
    const std::string label = "nlink N=" + std::to_string(links);
    bench(label.c_str(), *m);
  }
  const auto duffing = swimcont::PluginLoader::instantiate(loader.open("duffing"), {});
  bench("duffing (AD)", *duffing);
  return 0;
}

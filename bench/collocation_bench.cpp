// Collocation timings on the swimmer's case 4 at omega = 2 (A_1 = 0.5, A_2 = 0, k_1 = 0.01,
// k_2 = 1), on its symmetric orbit: assembly (linearise), factorisation with condensation, KLU
// and UMFPACK, one full Newton iteration (linearise + factorise + solve), unbordered and
// bordered as pseudo-arclength continuation solves it, and the monodromy by condensation, for
// NTST 10..400 at NCOL 4. Full-period formulation unless the benchmark name says "Half".
// Run (see docs/benchmarks.md for the results):
//   build-coll/bench/collocation_bench --benchmark_min_time=0.2 --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include "core/collocation.hpp"
#include "core/condensation_solver.hpp"
#include "core/floquet.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"
#include "core/sparse_linear_solver.hpp"
#include "core/thread_pool.hpp"

#include <benchmark/benchmark.h>

#include <memory>

namespace swimcont {
namespace {

struct Case4 {
  std::unique_ptr<Model> model;
  Eigen::VectorXd p;
  Eigen::VectorXd z0;  // on the symmetric orbit (shooting)
};

const Case4& case4() {
  static const Case4 instance = [] {
    Case4 c;
    PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
    c.model = PluginLoader::instantiate(loader.open("nlink"), {{"links", 3}});
    c.p = c.model->default_parameters();
    c.p[c.model->parameter_index("A_1")] = 0.5;
    c.p[c.model->parameter_index("A_2")] = 0.0;
    c.p[c.model->parameter_index("k_1")] = 0.01;
    c.p[c.model->parameter_index("k_2")] = 1.0;
    c.p[c.model->parameter_index("omega")] = 2.0;
    c.z0 = shoot_periodic_orbit(*c.model, c.p, Eigen::Vector2d(-1.154, 0.048), OrbitSymmetry::half_period).initial_state;
    return c;
  }();
  return instance;
}

// A converged orbit on the given mesh.
struct Orbit {
  CollocationSystem system;
  Eigen::VectorXd u;
};
Orbit converged_orbit(int ntst, OrbitSymmetry symmetry) {
  const Case4& c = case4();
  const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
  Orbit orbit{CollocationSystem(*c.model, CollocationMesh(ntst, 4, span), symmetry), {}};
  orbit.u = orbit.system.discretise([&](double s) {
    return s == 0.0 ? c.z0 : integrate_flow(*c.model, c.p, c.z0, 0.0, s * c.model->period(c.p), false).state;
  });
  solve_collocation(orbit.system, c.p, orbit.u);
  return orbit;
}

void BM_Linearise(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  for (auto _ : state) {
    orbit.system.linearise(orbit.u, case4().p, -1, nullptr, jacobian, residual);
    benchmark::DoNotOptimize(jacobian.valuePtr());
  }
  state.counters["unknowns"] = orbit.system.size();
}

void BM_LineariseBordered(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  Eigen::VectorXd border = Eigen::VectorXd::Ones(orbit.system.size() + 1);
  const int omega = case4().model->frequency_parameter();
  for (auto _ : state) {
    orbit.system.linearise(orbit.u, case4().p, omega, &border, jacobian, residual);
    benchmark::DoNotOptimize(jacobian.valuePtr());
  }
}

// The continuation's border: the weighted orbit direction and a parameter component, unit length.
Eigen::VectorXd arclength_border(const Orbit& orbit) {
  Eigen::VectorXd border(orbit.system.size() + 1);
  border.head(orbit.system.size()) = orbit.system.inner_product_weights().cwiseProduct(orbit.u);
  border[orbit.system.size()] = 0.3;
  return border / border.norm();
}

// The Jacobian at the converged orbit, bordered (omega free, as continuation assembles it) or not.
Eigen::SparseMatrix<double> jacobian_at(const Orbit& orbit, bool bordered, Eigen::VectorXd& residual) {
  Eigen::SparseMatrix<double> jacobian;
  const Eigen::VectorXd border = arclength_border(orbit);
  orbit.system.linearise(orbit.u, case4().p, bordered ? case4().model->frequency_parameter() : -1,
                         bordered ? &border : nullptr, jacobian, residual);
  if (bordered) residual.conservativeResize(residual.size() + 1), residual[residual.size() - 1] = 0.0;
  return jacobian;
}

void factorize_benchmark(benchmark::State& state, const std::string& solver_name, bool bordered) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::VectorXd residual;
  const Eigen::SparseMatrix<double> jacobian = jacobian_at(orbit, bordered, residual);
  auto solver = make_collocation_linear_solver(solver_name, orbit.system);
  solver->analyze(jacobian);
  solver->factorize(jacobian);
  for (auto _ : state) solver->factorize(jacobian);
}
void BM_FactorizeCondensation(benchmark::State& state) { factorize_benchmark(state, "condensation", false); }
void BM_FactorizeKlu(benchmark::State& state) { factorize_benchmark(state, "klu", false); }
void BM_FactorizeUmfpack(benchmark::State& state) { factorize_benchmark(state, "umfpack", false); }
void BM_FactorizeBorderedCondensation(benchmark::State& state) { factorize_benchmark(state, "condensation", true); }
void BM_FactorizeBorderedKlu(benchmark::State& state) { factorize_benchmark(state, "klu", true); }
void BM_FactorizeBorderedUmfpack(benchmark::State& state) { factorize_benchmark(state, "umfpack", true); }

void solve_benchmark(benchmark::State& state, const std::string& solver_name, bool bordered) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::VectorXd residual;
  const Eigen::SparseMatrix<double> jacobian = jacobian_at(orbit, bordered, residual);
  auto solver = make_collocation_linear_solver(solver_name, orbit.system);
  solver->analyze(jacobian);
  solver->factorize(jacobian);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve(residual));
}
void BM_SolveBorderedCondensation(benchmark::State& state) { solve_benchmark(state, "condensation", true); }
void BM_SolveBorderedKlu(benchmark::State& state) { solve_benchmark(state, "klu", true); }
void BM_SolveBorderedUmfpack(benchmark::State& state) { solve_benchmark(state, "umfpack", true); }

// One Newton iteration at the converged orbit: linearise + factorise + solve (the pattern is
// analysed once, outside the loop, as solve_collocation and the continuation do). Bordered:
// the corrector's iteration of pseudo-arclength continuation in omega.
void newton_benchmark(benchmark::State& state, const std::string& solver_name, OrbitSymmetry symmetry,
                      bool bordered = false, int threads = 1) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), symmetry);
  std::shared_ptr<const IntervalExecutor> executor;
  if (threads > 1) {
    executor = std::make_shared<const IntervalExecutor>(*case4().model, threads);
    orbit.system.set_executor(executor);
  }
  Eigen::VectorXd residual;
  Eigen::SparseMatrix<double> jacobian = jacobian_at(orbit, bordered, residual);
  const Eigen::VectorXd border = arclength_border(orbit);
  const int omega = case4().model->frequency_parameter();
  auto solver = make_collocation_linear_solver(solver_name, orbit.system);
  solver->analyze(jacobian);
  Eigen::VectorXd rhs(jacobian.rows()), x;
  rhs.setZero();
  for (auto _ : state) {
    orbit.system.linearise(orbit.u, case4().p, bordered ? omega : -1, bordered ? &border : nullptr, jacobian, residual);
    solver->factorize(jacobian);
    rhs.head(residual.size()) = residual;  // the border's entry stays 0
    solver->solve_into(rhs, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["unknowns"] = static_cast<double>(jacobian.rows());
}
void BM_NewtonIterationCondensation(benchmark::State& state) { newton_benchmark(state, "condensation", OrbitSymmetry::none); }
void BM_NewtonIterationKlu(benchmark::State& state) { newton_benchmark(state, "klu", OrbitSymmetry::none); }
void BM_NewtonIterationUmfpack(benchmark::State& state) { newton_benchmark(state, "umfpack", OrbitSymmetry::none); }
void BM_NewtonIterationKluHalf(benchmark::State& state) { newton_benchmark(state, "klu", OrbitSymmetry::half_period); }
void BM_BorderedIterationCondensation(benchmark::State& state) {
  newton_benchmark(state, "condensation", OrbitSymmetry::none, true);
}
// The same on two threads (wall time: UseRealTime below).
void BM_BorderedIterationCondensation2Threads(benchmark::State& state) {
  newton_benchmark(state, "condensation", OrbitSymmetry::none, true, 2);
}
void BM_BorderedIterationCondensationHalf2Threads(benchmark::State& state) {
  newton_benchmark(state, "condensation", OrbitSymmetry::half_period, true, 2);
}

// The floor's model part: the one plugin call per collocation point a bordered iteration in
// omega needs (f, f_z, df/domega, f_t), at the orbit's collocation points, and nothing else.
// The floor of a bordered iteration is this + BM_FactorizeBorderedCondensation +
// BM_SolveBorderedCondensation: model evaluations and the structured elimination, without
// assembly (which only combines node values and writes the blocks).
void BM_FloorModelEvaluations(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  const Model& model = *case4().model;
  const int n = model.state_dimension(), ntst = orbit.system.mesh().ntst(), ncol = orbit.system.mesh().ncol();
  const double period = model.period(case4().p);
  std::vector<double> t(ntst * ncol);
  Eigen::MatrixXd z(n, ntst * ncol);
  for (int j = 0; j < ntst; ++j)
    for (int c = 0; c < ncol; ++c) {
      const double s = orbit.system.mesh().points()[j] + orbit.system.mesh().width(j) * orbit.system.mesh().gauss_points()[c];
      t[j * ncol + c] = period * s;
      z.col(j * ncol + c) = orbit.system.evaluate(orbit.u, s);
    }
  Eigen::VectorXd f(n), ft(n), fp(n);
  Eigen::MatrixXd fz(n, n);
  const int omega = model.frequency_parameter();
  for (auto _ : state)
    for (int q = 0; q < ntst * ncol; ++q)
      model.evaluate(t[q], z.col(q).data(), case4().p.data(), f.data(), fz.data(), omega, fp.data(), ft.data());
}

// The period map from the condensation's factors of the last iteration (what the continuation
// uses for the multipliers now): n x n work per interval.
void BM_MonodromyFromFactors(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::VectorXd residual;
  const Eigen::SparseMatrix<double> jacobian = jacobian_at(orbit, true, residual);
  auto solver = make_condensation_solver(orbit.system);
  solver->analyze(jacobian);
  solver->factorize(jacobian);
  Eigen::MatrixXd map;
  for (auto _ : state) {
    condensed_period_map(*solver, map);
    benchmark::DoNotOptimize(floquet_multipliers(map));
  }
}

void BM_BorderedIterationKlu(benchmark::State& state) { newton_benchmark(state, "klu", OrbitSymmetry::none, true); }
void BM_BorderedIterationUmfpack(benchmark::State& state) { newton_benchmark(state, "umfpack", OrbitSymmetry::none, true); }
void BM_BorderedIterationCondensationHalf(benchmark::State& state) {
  newton_benchmark(state, "condensation", OrbitSymmetry::half_period, true);
}

void BM_MonodromyByCondensation(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  for (auto _ : state) benchmark::DoNotOptimize(floquet_multipliers(orbit.system.period_map_jacobian(orbit.u, case4().p)));
}

// The same from the Jacobian the last Newton step assembled (no model evaluations).
void BM_MonodromyFromJacobian(benchmark::State& state) {
  const Orbit orbit = converged_orbit(static_cast<int>(state.range(0)), OrbitSymmetry::none);
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  orbit.system.linearise(orbit.u, case4().p, -1, nullptr, jacobian, residual);
  for (auto _ : state) benchmark::DoNotOptimize(floquet_multipliers(orbit.system.period_map_jacobian(jacobian)));
}

#define SWIMCONT_NTST_RANGE ->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Linearise) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_LineariseBordered) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeKlu) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeUmfpack) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeBorderedCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeBorderedKlu) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FactorizeBorderedUmfpack) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_SolveBorderedCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_SolveBorderedKlu) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_SolveBorderedUmfpack) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_NewtonIterationCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_NewtonIterationKlu) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_NewtonIterationUmfpack) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_NewtonIterationKluHalf) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_BorderedIterationCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_BorderedIterationKlu) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_BorderedIterationUmfpack) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_BorderedIterationCondensationHalf) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_MonodromyByCondensation) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_MonodromyFromJacobian) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_MonodromyFromFactors) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_FloorModelEvaluations) SWIMCONT_NTST_RANGE;
BENCHMARK(BM_BorderedIterationCondensation2Threads) SWIMCONT_NTST_RANGE->UseRealTime();
BENCHMARK(BM_BorderedIterationCondensationHalf2Threads) SWIMCONT_NTST_RANGE->UseRealTime();

}  // namespace
}  // namespace swimcont

BENCHMARK_MAIN();

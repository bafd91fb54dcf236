// The thread pool and the per-interval parallel work (core/thread_pool.hpp): every chunk run
// once, errors passed on, and results bitwise identical with one and two threads, from one
// linearisation up to a case-4-like continuation with a pitchfork and the branches switched
// onto there. Also: the multipliers from the condensation's factors against the period map of
// the assembled Jacobian, and no allocation in a Newton iteration once its workspaces exist.
#include "case4_setup.hpp"
#include "continuation/continuation.hpp"
#include "core/collocation.hpp"
#include "core/condensation_solver.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/starting_orbit.hpp"
#include "core/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

// Counts the allocations of this process (the plugin's too: they resolve to these operators).
// (GCC takes free() in a replacement operator delete for a mismatch: it is not one here.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too (std::stable_sort's buffer): each allocation and its release must go
// through the same pair, or AddressSanitizer reports a new/free mismatch.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace swimcont {
namespace {

using swimcont_test::case4_parameters;
std::unique_ptr<Model> load_nlink() { return swimcont_test::load_three_link_swimmer(); }

template <typename A, typename B>
bool same_bits(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  using Scalar = typename A::Scalar;
  static_assert(std::is_same_v<Scalar, typename B::Scalar>);
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> x = a, y = b;
  return std::memcmp(x.data(), y.data(), sizeof(Scalar) * static_cast<size_t>(x.size())) == 0;
}

TEST(ThreadPool, EveryChunkRunsOnceOnAThreadOfThePool) {
  ThreadPool pool(3);
  ASSERT_EQ(pool.size(), 3);
  for (int round = 0; round < 200; ++round) {
    const int chunks = 1 + round % 13;
    std::vector<int> ran(chunks, 0), by(chunks, -1);
    pool.run(chunks, [&](int w, int c) { ran[c] += 1, by[c] = w; });
    for (int c = 0; c < chunks; ++c) {
      ASSERT_EQ(ran[c], 1) << "round " << round << " chunk " << c;
      ASSERT_TRUE(by[c] >= 0 && by[c] < 3);
    }
  }
  auto model = load_nlink();
  IntervalExecutor executor(*model, 2);
  EXPECT_EQ(executor.threads(), 2);
  EXPECT_EQ(&executor.model(0), model.get());
  EXPECT_NE(&executor.model(1), model.get());
  for (int count : {1, 2, 3, 7, 50}) {
    std::vector<int> hits(count, 0);
    std::vector<int> worker_of(count, -1);
    executor.for_chunks(count, [&](int w, int begin, int end) {
      for (int j = begin; j < end; ++j) hits[j] += 1, worker_of[j] = w;
    });
    for (int j = 0; j < count; ++j) EXPECT_EQ(hits[j], 1) << count << " " << j;
    for (int j = 0; j < count; ++j) EXPECT_TRUE(worker_of[j] == 0 || worker_of[j] == 1);
  }
}

TEST(ThreadPool, ExceptionsReachTheCallerAndTheLowestChunkWins) {
  ThreadPool pool(2);
  try {
    pool.run(6, [](int, int c) { throw std::runtime_error("chunk " + std::to_string(c)); });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "chunk 0");
  }
  try {
    pool.run(6, [](int, int c) {
      if (c >= 3) throw NumericalError("from chunk " + std::to_string(c));
    });
    FAIL() << "no exception";
  } catch (const NumericalError& e) {
    EXPECT_STREQ(e.what(), "from chunk 3");
  }
  // Still usable, and a nested call runs in turn instead of deadlocking.
  std::atomic<int> inner{0};
  pool.run(2, [&](int, int) { pool.run(3, [&](int, int) { inner += 1; }); });
  EXPECT_EQ(inner.load(), 6);
}

// A converged orbit of case 4 on a full-period mesh (both branches' formulations are covered by
// the continuation test below).
struct Orbit {
  std::unique_ptr<Model> model = load_nlink();
  Eigen::VectorXd p = case4_parameters(*model, 2.0);
  std::shared_ptr<CollocationSystem> system;
  Eigen::VectorXd u;
  explicit Orbit(int ntst, OrbitSymmetry symmetry = OrbitSymmetry::half_period) {
    system = std::make_shared<CollocationSystem>(*model, CollocationMesh(ntst, 4, symmetry == OrbitSymmetry::none ? 1.0 : 0.5),
                                                 symmetry);
    u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
  }
  Eigen::VectorXd border() const {
    Eigen::VectorXd b(system->size() + 1);
    b.head(system->size()) = system->inner_product_weights().cwiseProduct(u);
    b[system->size()] = 0.3;
    return b / b.norm();
  }
};

TEST(ParallelCollocation, LinearisationSolveAndPeriodMapAreBitwiseTheSameWithTwoThreads) {
  Orbit orbit(30, OrbitSymmetry::none);
  const int omega = orbit.model->frequency_parameter();
  const Eigen::VectorXd border = orbit.border();
  auto compute = [&](Eigen::SparseMatrix<double>& jacobian, Eigen::VectorXd& residual, Eigen::VectorXd& x,
                     Eigen::MatrixXd& map, Eigen::MatrixXd& map_evaluated) {
    orbit.system->linearise(orbit.u, orbit.p, omega, &border, jacobian, residual);
    auto solver = make_condensation_solver(*orbit.system);
    solver->analyze(jacobian);
    solver->factorize(jacobian);
    Eigen::VectorXd rhs(orbit.system->size() + 1);
    for (int i = 0; i < rhs.size(); ++i) rhs[i] = std::sin(1.0 + i);
    solver->solve_into(rhs, x);
    ASSERT_TRUE(condensed_period_map(*solver, map));
    map_evaluated = orbit.system->period_map_jacobian(orbit.u, orbit.p);
  };
  Eigen::SparseMatrix<double> j1, j2;
  Eigen::VectorXd r1, r2, x1, x2;
  Eigen::MatrixXd m1, m2, e1, e2;
  compute(j1, r1, x1, m1, e1);
  auto executor = std::make_shared<const IntervalExecutor>(*orbit.model, 2);
  orbit.system->set_executor(executor);
  ASSERT_NE(orbit.system->executor(), nullptr);
  compute(j2, r2, x2, m2, e2);
  EXPECT_EQ(j1.nonZeros(), j2.nonZeros());
  EXPECT_EQ(std::memcmp(j1.valuePtr(), j2.valuePtr(), sizeof(double) * j1.nonZeros()), 0);
  EXPECT_TRUE(same_bits(r1, r2));
  EXPECT_TRUE(same_bits(x1, x2));
  EXPECT_TRUE(same_bits(m1, m2));
  EXPECT_TRUE(same_bits(e1, e2));
  // The executor's owner gone, the system works on one thread again.
  executor.reset();
  EXPECT_EQ(orbit.system->executor(), nullptr);
}

TEST(ParallelCollocation, PeriodMapFromTheFactorsIsThatOfTheAssembledJacobian) {
  // Half period (the last block stored times S) and full period, at omega = 2 (multipliers
  // about 1e-3 and below) and near the upper pitchfork (a half-map eigenvalue near -1).
  for (double omega : {2.0, 8.7}) {
    for (OrbitSymmetry symmetry : {OrbitSymmetry::half_period, OrbitSymmetry::none}) {
      Orbit orbit(40, symmetry);
      orbit.p = case4_parameters(*orbit.model, omega);
      orbit.u = orbit_from_initial_state(*orbit.system, orbit.p, Eigen::VectorXd::Zero(2), 5);
      const Eigen::VectorXd border = orbit.border();
      Eigen::SparseMatrix<double> jacobian;
      Eigen::VectorXd residual;
      orbit.system->linearise(orbit.u, orbit.p, orbit.model->frequency_parameter(), &border, jacobian, residual);
      auto solver = make_condensation_solver(*orbit.system);
      Eigen::MatrixXd from_factors;
      EXPECT_FALSE(condensed_period_map(*solver, from_factors));  // nothing factorised yet
      solver->analyze(jacobian);
      solver->factorize(jacobian);
      ASSERT_TRUE(condensed_period_map(*solver, from_factors));
      const Eigen::MatrixXd assembled = orbit.system->period_map_jacobian(jacobian);
      const double scale = std::max(1.0, assembled.cwiseAbs().maxCoeff());
      EXPECT_LT((from_factors - assembled).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << "omega " << omega << " symmetric " << (symmetry == OrbitSymmetry::half_period) << "\n"
          << from_factors << "\n" << assembled;
    }
  }
}

TEST(ParallelCollocation, ANewtonIterationAllocatesNothingOnceSized) {
  Orbit orbit(30);
  const Eigen::VectorXd border = orbit.border();
  const int omega = orbit.model->frequency_parameter();
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual, x, rhs(orbit.system->size() + 1);
  rhs.setOnes();
  auto solver = make_condensation_solver(*orbit.system);
  auto iteration = [&] {
    orbit.system->linearise(orbit.u, orbit.p, omega, &border, jacobian, residual);
    solver->factorize(jacobian);
    solver->solve_into(rhs, x);
  };
  orbit.system->linearise(orbit.u, orbit.p, omega, &border, jacobian, residual);
  solver->analyze(jacobian);
  iteration();  // sizes every workspace
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) iteration();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

// A case-4-like run: the symmetric branch up from omega = 2 through the pitchfork at 8.77 (with
// mesh adaptation, zeros and extrema of measures, a user point), then a few points of both
// asymmetric branches switched onto there.
std::vector<Branch> case4_run(int threads) {
  static auto model = load_nlink();
  const Eigen::VectorXd p = case4_parameters(*model, 2.0);
  ContinuationSettings s;
  s.parameter = "omega";
  s.lower = 0.085;
  s.upper = 10.0;
  s.log_scale = true;
  s.ds = 0.05;
  s.max_points = 14;
  s.user_points = {3.0};
  s.zero_observables = {"d"};
  s.extremum_observables = {"V_bar"};
  s.threads = threads;
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(30, 4, 0.5), OrbitSymmetry::half_period);
  const Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
  ContinuationRun run(*model, p, s);
  const Branch& symmetric = run.trace(system, u);
  const SpecialPoint* pitchfork = nullptr;
  for (const auto& sp : symmetric.special_points)
    if (sp.type == SpecialPointType::pitchfork) pitchfork = &sp;
  if (pitchfork) {
    const SpecialPoint copy = *pitchfork;  // switch_at appends to the branches
    run.switch_at(copy);
  }
  return run.branches();
}

TEST(ParallelContinuation, TwoThreadsGiveBitwiseTheSameBranches) {
  const std::vector<Branch> one = case4_run(1), two = case4_run(2);
  ASSERT_GE(one.size(), 3u) << "the pitchfork at omega = 8.77 was not found";
  ASSERT_EQ(one.size(), two.size());
  int points = 0;
  for (size_t b = 0; b < one.size(); ++b) {
    ASSERT_EQ(one[b].points.size(), two[b].points.size()) << "branch " << b;
    ASSERT_EQ(one[b].special_points.size(), two[b].special_points.size()) << "branch " << b;
    EXPECT_EQ(one[b].stop, two[b].stop);
    for (size_t i = 0; i < one[b].points.size(); ++i) {
      const BranchPoint &x = one[b].points[i], &y = two[b].points[i];
      SCOPED_TRACE("branch " + std::to_string(b) + " point " + std::to_string(i));
      EXPECT_TRUE(same_bits(x.u, y.u));
      EXPECT_TRUE(same_bits(x.p, y.p));
      EXPECT_TRUE(same_bits(x.tangent, y.tangent));
      EXPECT_TRUE(same_bits(x.multipliers.values, y.multipliers.values));
      EXPECT_EQ(x.measures.values, y.measures.values);
      EXPECT_EQ(x.newton_iterations, y.newton_iterations);
      EXPECT_EQ(x.label_type, y.label_type);
      ++points;
    }
    for (size_t i = 0; i < one[b].special_points.size(); ++i) {
      EXPECT_EQ(one[b].special_points[i].type, two[b].special_points[i].type);
      EXPECT_TRUE(same_bits(one[b].special_points[i].point.p, two[b].special_points[i].point.p));
    }
  }
  EXPECT_GT(points, 20);
}

}  // namespace
}  // namespace swimcont

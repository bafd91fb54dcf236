// The corrector's stopping test (continuation/corrector.hpp, newton_converged): the contraction
// bound stops Newton an iteration early only when it proves the tolerance, and on the case-4
// branch it saves iterations without moving the pitchfork.
#include "case4_setup.hpp"
#include "continuation/continuation.hpp"
#include "continuation/corrector.hpp"
#include "core/collocation.hpp"
#include "core/plugin_loader.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace swimcont {
namespace {

using detail::newton_converged;

// Newton's iterates for a scalar equation with a known root: the iteration the test stops at
// (0: never within `max`) and the relative error of that iterate, in the corrector's measure.
struct Stop {
  int iteration = 0;
  double error = 0.0;
};
Stop run_scalar_newton(const std::function<double(double)>& step, double x0, double root, double tolerance,
                       double reuse, bool plain) {
  double x = x0, previous = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= 50; ++it) {
    const double dx = step(x);
    x += dx;
    const double size = std::abs(dx) / (1.0 + std::abs(x));
    if (plain ? size < tolerance : newton_converged(size, previous, tolerance, reuse))
      return {it, std::abs(x - root) / (1.0 + std::abs(x))};
    previous = size;
  }
  return {};
}

TEST(ContinuationNewton, TheBoundStopsAnIterationEarlyOnlyWhereItProvesTheTolerance) {
  const auto sqrt2 = [](double x) { return -(x * x - 2.0) / (2.0 * x); };
  const double root = std::sqrt(2.0);
  // x^2 = 2 from x = 3: quadratic convergence, updates 0.41, 0.15, 2.0e-2, 3.3e-4, 9.0e-8,
  // 7.0e-15; the bound after the fifth is 2.5e-11. With tolerances 1e-8 and 1e-10 the plain
  // test's sixth update only confirms convergence; with 1e-6 (bound after the fourth 5.5e-6)
  // and 1e-12 both tests stop together.
  for (const auto& [tolerance, saved] : std::vector<std::pair<double, int>>{{1e-6, 0}, {1e-8, 1}, {1e-10, 1}, {1e-12, 0}}) {
    SCOPED_TRACE(tolerance);
    const Stop plain = run_scalar_newton(sqrt2, 3.0, root, tolerance, 1.0, true);
    const Stop bound = run_scalar_newton(sqrt2, 3.0, root, tolerance, 1.0, false);
    ASSERT_GT(plain.iteration, 0);
    EXPECT_EQ(bound.iteration, plain.iteration - saved);
    EXPECT_LT(bound.error, tolerance);
  }
  // The reuse cap: an update above it is never the last (its factorisation would not serve
  // the point), even where the bound proves the tolerance.
  const Stop capped = run_scalar_newton(sqrt2, 3.0, root, 1e-8, 1e-9, false);
  const Stop plain = run_scalar_newton(sqrt2, 3.0, root, 1e-8, 1.0, true);
  EXPECT_EQ(capped.iteration, plain.iteration);
}

TEST(ContinuationNewton, LinearConvergenceStopsOnlyWhereTheBoundHolds) {
  // x -> theta x (a contraction, root 0): the error left after an update of size s is
  // theta / (1 - theta) s exactly, so the bound is sharp.
  for (double theta : {0.3, 0.45, 0.6, 0.9}) {
    SCOPED_TRACE(theta);
    const auto contract = [theta](double x) { return (theta - 1.0) * x; };
    const Stop plain = run_scalar_newton(contract, 1.0, 0.0, 1e-10, 1.0, true);
    const Stop bound = run_scalar_newton(contract, 1.0, 0.0, 1e-10, 1.0, false);
    if (theta >= 0.5) {
      EXPECT_EQ(bound.iteration, plain.iteration);  // no estimate trusted there: the plain test
    } else {
      EXPECT_LT(bound.error, 1e-10);
      EXPECT_LE(bound.iteration, plain.iteration);
    }
  }
  // No previous update (the first iteration) and a growing update never stop by the bound.
  EXPECT_FALSE(newton_converged(1e-9, std::numeric_limits<double>::infinity(), 1e-10, 1e-9));
  EXPECT_FALSE(newton_converged(1e-9, 1e-10, 1e-10, 1e-9));
  EXPECT_TRUE(newton_converged(1e-9, 1e-3, 1e-10, 1e-9));   // theta 1e-6: error about 1e-15
  EXPECT_FALSE(newton_converged(2e-9, 1e-3, 1e-10, 1e-9));  // above the reuse cap
}

// The symmetric case-4 branch from omega = 2 up to the range end 10 (NTST 50, the upper
// pitchfork located), with the given Newton tolerance: the branch and the corrector's work.
struct BranchWork {
  Branch branch;
  long iterations = 0;  // all, the location's included
  int step_iterations = 0;
  int omega = 0;  // the parameter's index
};
BranchWork case4_symmetric_branch(double newton_tolerance, int direction = +1) {
  static const auto model = swimcont_test::load_three_link_swimmer();
  Eigen::VectorXd p = swimcont_test::case4_parameters(*model, 2.0);
  ContinuationSettings s;
  s.parameter = "omega";
  s.lower = 0.085;
  s.upper = 10.0;
  s.log_scale = true;
  s.threads = 1;
  s.newton_tolerance = newton_tolerance;
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(50, 4, 0.5), OrbitSymmetry::half_period);
  const Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
  ContinuationRun run(*model, p, s);
  BranchWork work;
  work.omega = model->parameter_index("omega");
  const long before = corrector_counts().iterations.load();
  work.branch = run.trace(system, u, direction);
  work.iterations = corrector_counts().iterations.load() - before;
  for (size_t i = 1; i < work.branch.points.size(); ++i)
    if (work.branch.points[i].label_type.empty() || work.branch.points[i].label_type == "end")
      work.step_iterations += work.branch.points[i].newton_iterations;
  return work;
}

TEST(ContinuationNewton, Case4BranchTakesFewerIterationsAndKeepsItsPitchfork) {
  const BranchWork work = case4_symmetric_branch(1e-10);
  ASSERT_EQ(work.branch.stop, StopReason::range_end);
  std::vector<double> pitchforks;
  for (const auto& sp : work.branch.special_points)
    if (sp.type == SpecialPointType::pitchfork) pitchforks.push_back(sp.point.p[work.omega]);
  // The same branch with the plain test (update below the tolerance) took 39 iterations in its
  // steps and 77 in all, the location's included (the same 14 points: the step control counts
  // the plain test's iterations, so the steps are the same).
  EXPECT_EQ(work.branch.points.size(), 14u);
  EXPECT_LE(work.step_iterations, 36);
  EXPECT_LE(work.iterations, 74);
  // The pitchfork where a much tighter corrector puts it (the bound stops there too, but an
  // update of 1e-12 leaves the iterate within 1e-13): within the location tolerance.
  const BranchWork tight = case4_symmetric_branch(1e-13);
  std::vector<double> tight_pitchforks;
  for (const auto& sp : tight.branch.special_points)
    if (sp.type == SpecialPointType::pitchfork) tight_pitchforks.push_back(sp.point.p[work.omega]);
  ASSERT_EQ(pitchforks.size(), 1u);
  ASSERT_EQ(tight_pitchforks.size(), 1u);
  EXPECT_NEAR(pitchforks[0], tight_pitchforks[0], 1e-9);
}

// Down from omega = 2 through the lower pitchfork to the range end: a branch long enough for the
// step control to tell the counts apart. With the plain test: 55 points, 203 iterations in its
// steps, 256 in all; fed the bound's counts the step control would grow the steps sooner (49
// points), so it is fed the plain test's (plain_iterations) and the steps are the same.
TEST(ContinuationNewton, Case4BranchDownKeepsItsStepsAndSavesIterations) {
  const BranchWork work = case4_symmetric_branch(1e-10, -1);
  ASSERT_EQ(work.branch.stop, StopReason::range_end);
  EXPECT_EQ(work.branch.points.size(), 55u);
  EXPECT_LE(work.step_iterations, 183);
  EXPECT_LE(work.iterations, 236);
}

}  // namespace
}  // namespace swimcont

// Gait optimisation (continuation/gait_optimisation.hpp), each result checked against an
// independent number: the exact resonance of the forced linear oscillator, finite differences
// of the reduced objective (every evaluation a new Newton solve), the extremum the continuation
// locates by its test function on the paper's case 2, and perturbations around a 2-D optimum.
#include "continuation/continuation.hpp"
#include "continuation/gait_optimisation.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"
#include "core/simulation.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <atomic>
#include <cmath>
#include <complex>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>

namespace swimcont {
namespace {

std::unique_ptr<Model> load(const std::string& name, std::vector<std::pair<std::string, int64_t>> options = {}) {
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open(name), options);
}

struct Start {
  std::shared_ptr<CollocationSystem> system;
  Eigen::VectorXd u;
};

// A symmetric orbit on half a period from a simulated transient.
Start symmetric_start(const Model& model, const Eigen::VectorXd& p, int ntst, int periods = 40) {
  Start s;
  s.system = std::make_shared<CollocationSystem>(model, CollocationMesh(ntst, 4, 0.5), OrbitSymmetry::half_period);
  s.u = orbit_from_initial_state(*s.system, p, Eigen::VectorXd::Zero(model.state_dimension()), periods);
  EXPECT_TRUE(solve_collocation(*s.system, p, s.u).converged);
  return s;
}

// The model's defaults with some parameters set by name.
Eigen::VectorXd parameters_of(const Model& m, std::initializer_list<std::pair<const char*, double>> values) {
  Eigen::VectorXd p = m.default_parameters();
  for (const auto& [name, value] : values) p[m.parameter_index(name)] = value;
  return p;
}

// Paper case 2 (Fig. 5): A_1 = 0.5, A_2 = 0, k_1 = k_2 = 1.
Eigen::VectorXd case2_parameters(const Model& m, double omega) {
  return parameters_of(m, {{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 1.0}, {"k_2", 1.0}, {"omega", omega}});
}

// The forced linear oscillator from omega = 0.8, and its largest amplitude over omega in [0.5, 3].
struct Resonance {
  std::unique_ptr<Model> model = load("linear_oscillator");
  Eigen::VectorXd p = parameters_of(*model, {{"omega", 0.8}});
  Start s = symmetric_start(*model, p, 20);
  GaitOptimisationProblem problem = [] {
    GaitOptimisationProblem r;
    r.objective = "amplitude_x";
    r.variables = {{"omega", 0.5, 3.0}};
    return r;
  }();
};

TEST(GaitOptimisation, LinearOscillatorResonanceIsExact) {
  // x'' + c x' + k x = A cos(omega t): the amplitude A / |k - omega^2 + i c omega| is largest
  // at omega = sqrt(k - c^2 / 2).
  const Resonance r;
  const auto& [model, p, s, problem] = r;
  const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, {});
  ASSERT_TRUE(best.converged) << best.message;
  const double c = p[model->parameter_index("c")], k = p[model->parameter_index("k")];
  const double exact = std::sqrt(k - c * c / 2);
  std::cout << std::setprecision(10) << "resonance: omega = " << best.variables[0] << " (exact " << exact << "), " << best.iterations
            << " iterations, " << best.orbits_solved << " orbits\n";
  EXPECT_NEAR(best.variables[0], exact, 1e-7);
  const double amplitude = p[model->parameter_index("A")] / std::abs(std::complex<double>(k - exact * exact, c * exact));
  EXPECT_NEAR(best.objective, amplitude, 1e-8 * amplitude);
  EXPECT_EQ(best.variables_at_bound, std::vector<int>{0});
  EXPECT_TRUE(best.stable);
}

TEST(GaitOptimisation, GradientMatchesFiniteDifferencesOfTheReducedObjective) {
  // Case 7's six-link swimmer, the gradient of V_bar in (omega, psi, A_1): sensitivities and
  // measure differences against central differences of J(x), each J a new Newton solve.
  auto model = load("nlink", {{"links", 6}, {"body_link", 1}});
  Eigen::VectorXd p = model->default_parameters();
  for (const char* a : {"A_1", "A_2", "A_3", "A_4", "A_5"}) p[model->parameter_index(a)] = 1.0;
  p[model->parameter_index("omega")] = 1.3;
  p[model->parameter_index("psi")] = 0.9;
  const Start s = symmetric_start(*model, p, 30, 30);
  const std::vector<int> variables{model->parameter_index("omega"), model->parameter_index("psi"),
                                   model->parameter_index("A_1")};
  for (const std::string measure : {"V_bar", "d", "efficiency", "amplitude_phi_1"}) {
    Eigen::VectorXd u = s.u;
    const ReducedObjective r = reduced_objective(*s.system, u, p, variables, measure);
    for (size_t k = 0; k < variables.size(); ++k) {
      const double h = 1e-4;
      auto value_at = [&](double shift) {
        Eigen::VectorXd q = p, v = u;
        q[variables[k]] += shift;
        return reduced_objective(*s.system, v, q, variables, measure).value;
      };
      // Richardson-extrapolated central difference: O(h^4).
      const double d1 = (value_at(h) - value_at(-h)) / (2 * h), d2 = (value_at(2 * h) - value_at(-2 * h)) / (4 * h);
      const double fd = (4 * d1 - d2) / 3;
      EXPECT_NEAR(r.gradient[static_cast<Eigen::Index>(k)], fd, 1e-7 * std::max(1.0, std::abs(fd)))
          << measure << " along parameter " << model->parameters()[variables[k]].name;
      EXPECT_NEAR(r.gradient[static_cast<Eigen::Index>(k)], fd, 1e-6 * std::abs(fd) + 1e-12) << measure;
    }
  }
}

TEST(GaitOptimisation, Case2OptimaMatchTheContinuationExtrema) {
  // Two independent methods for the same number: the continuation locates the extremum of
  // |d| and of |V_bar| along omega by the zero of d(measure)/ds (its extremum test), the
  // optimiser by Ipopt on the reduced objective.
  auto model = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p = case2_parameters(*model, 4.0);
  const Start s = symmetric_start(*model, p, 40);
  ContinuationSettings settings;
  settings.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  settings.ds_max = 0.5;
  settings.parameter = "omega";
  settings.lower = 1.0;
  settings.upper = 12.0;
  settings.zero_observables = {};
  settings.extremum_observables = {"d", "V_bar"};
  ContinuationRun run(*model, p, settings);
  std::map<std::string, double> located;
  for (int direction : {-1, 1}) {
    const Branch& b = run.trace(s.system, s.u, direction);
    for (const auto& sp : b.special_points)
      if (sp.type == SpecialPointType::extremum) located[sp.observable] = sp.point.p[model->parameter_index("omega")];
  }
  ASSERT_EQ(located.size(), 2u);
  for (const auto& [measure, omega] : located) {
    GaitOptimisationProblem problem;
    problem.objective = measure;
    problem.absolute = true;
    problem.variables = {{"omega", 1.0, 12.0}};
    const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, {});
    ASSERT_TRUE(best.converged) << measure << ": " << best.message;
    std::cout << std::setprecision(10) << "case 2, max |" << measure << "|: optimiser omega = " << best.variables[0]
              << ", continuation extremum " << omega << "\n";
    EXPECT_NEAR(best.variables[0], omega, 1e-6) << measure;
  }
}

TEST(GaitOptimisation, TwoParameterOptimumIsALocalMaximum) {
  // Case 7's swimmer: the fastest (omega, psi). The gradient vanishes there, and shooting with
  // simulation confirms both the speed and that it is a maximum.
  auto model = load("nlink", {{"links", 6}, {"body_link", 1}});
  Eigen::VectorXd p = model->default_parameters();
  for (const char* a : {"A_1", "A_2", "A_3", "A_4", "A_5"}) p[model->parameter_index(a)] = 1.0;
  p[model->parameter_index("omega")] = 1.0;
  p[model->parameter_index("psi")] = 1.2;
  const Start s = symmetric_start(*model, p, 30, 30);
  GaitOptimisationProblem problem;
  problem.objective = "V_bar";
  problem.absolute = true;
  problem.variables = {{"omega", 0.2, 40.0}, {"psi", 0.0, 3.141592653589793}};
  const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, {});
  ASSERT_TRUE(best.converged) << best.message;
  std::cout << std::setprecision(10) << "case 7, max |V_bar|: omega = " << best.variables[0] << ", psi = " << best.variables[1]
            << ", V_bar = " << best.objective << ", " << best.iterations << " iterations, " << best.orbits_solved
            << " orbits\n";
  EXPECT_LT(best.gradient.norm(), 1e-6 * std::abs(best.objective));
  // An independent method: shooting (period map + Newton, variational equations) for the orbit,
  // then a simulated period for its V_bar, with no collocation involved. At the optimum it
  // agrees with the collocation's V_bar; every perturbation by 1e-3 is slower (by ~1e-7
  // relative, far above the simulation's error).
  auto shot_speed = [&](const Eigen::VectorXd& q) {
    const ShootingResult shot =
        shoot_periodic_orbit(*model, q, best.system->evaluate(best.u, 0.0), OrbitSymmetry::half_period);
    EXPECT_TRUE(shot.converged);
    SimulationOptions one;
    one.max_periods = 1;
    one.until_converged = false;
    one.integrator = {1e-12, 1e-13, 1e-4};
    return std::abs(simulate(*model, q, shot.initial_state, one).periods.back().V_bar);
  };
  const double at_optimum = shot_speed(best.parameters);
  EXPECT_NEAR(at_optimum, std::abs(best.objective), 1e-9 * at_optimum);
  for (int k = 0; k < 2; ++k)
    for (double shift : {-1e-3, 1e-3}) {
      Eigen::VectorXd q = best.parameters;
      q[model->parameter_index(problem.variables[k].parameter)] += shift;
      EXPECT_LT(shot_speed(q), at_optimum) << problem.variables[k].parameter << " + " << shift;
    }
}

TEST(GaitOptimisation, PowerConstraintIsActiveAtTheConstrainedOptimum) {
  // Case 2: the fastest omega under a cap on the mean input power below the unconstrained
  // optimum's: the cap binds (power = cap) and the speed is the best the cap allows.
  auto model = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p = case2_parameters(*model, 3.0);
  const Start s = symmetric_start(*model, p, 40);
  GaitOptimisationProblem free_problem;
  free_problem.objective = "V_bar";
  free_problem.absolute = true;
  free_problem.variables = {{"omega", 1.0, 12.0}};
  const GaitOptimum unconstrained = optimise_gait(s.system, s.u, p, free_problem, {});
  ASSERT_TRUE(unconstrained.converged);
  const double power = unconstrained.measures.get("mean_input_power");
  GaitOptimisationProblem capped = free_problem;
  const double cap = 0.8 * power;
  capped.constraints = {{"mean_input_power", -std::numeric_limits<double>::infinity(), cap}};
  const GaitOptimum best = optimise_gait(s.system, s.u, p, capped, {});
  ASSERT_TRUE(best.converged) << best.message;
  EXPECT_NEAR(best.measures.get("mean_input_power"), cap, 1e-8 * cap);
  EXPECT_LT(std::abs(best.objective), std::abs(unconstrained.objective));
  EXPECT_LT(best.variables[0], unconstrained.variables[0]);  // power grows with omega here
}

TEST(GaitOptimisation, StabilityConstraintStopsTheOptimumAtThePitchfork) {
  // Case 4's symmetric gait is fastest at omega = 3.40, where it is unstable (between the
  // pitchforks at 1.1715 and 8.7688). Asked for the fastest stable symmetric gait from
  // omega = 10, the optimiser stops where stability is lost: on the upper pitchfork, which
  // shooting confirms (the half-period map has the eigenvalue -1 there, docs/theory.md section 5).
  auto model = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p =
      parameters_of(*model, {{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}, {"omega", 10.0}});
  const Start s = symmetric_start(*model, p, 50);
  GaitOptimisationProblem problem;
  problem.objective = "V_bar";
  problem.absolute = true;
  problem.variables = {{"omega", 2.0, 12.0}};
  problem.constraints = {{kMaxMultiplier, -std::numeric_limits<double>::infinity(), 1.0}};
  const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, {});
  ASSERT_TRUE(best.converged) << best.message;
  std::cout << std::setprecision(10) << "case 4, fastest stable symmetric gait: omega = " << best.variables[0]
            << ", max |mu| = " << best.constraint_values[0] << "\n";
  EXPECT_NEAR(best.constraint_values[0], 1.0, 1e-7);
  EXPECT_NEAR(best.variables[0], 8.768794167, 1e-5);  // the pitchfork the continuation locates
  const ShootingResult shot =
      shoot_periodic_orbit(*model, best.parameters, best.system->evaluate(best.u, 0.0), OrbitSymmetry::half_period);
  ASSERT_TRUE(shot.converged);
  const Eigen::VectorXcd eig = shot.map_jacobian.eigenvalues();
  double closest = 1e300;
  for (Eigen::Index i = 0; i < eig.size(); ++i) closest = std::min(closest, std::abs(eig[i] + 1.0));
  EXPECT_LT(closest, 1e-6);
}

TEST(GaitOptimisation, MonotoneObjectiveEndsOnItsBounds) {
  // Case 1 (Fig. 5): |d| falls monotonically with omega (checked here by solving the orbit at
  // omega = 1, 2, ..., 5), so over [1, 5] its maximum is the lower bound, its minimum the upper.
  auto model = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p =
      parameters_of(*model, {{"A_1", 0.5}, {"A_2", 0.5}, {"gamma_2", 1.5707963267948966}, {"omega", 2.0}});
  const Start s = symmetric_start(*model, p, 40);
  double previous = std::numeric_limits<double>::infinity();
  for (double omega = 1; omega <= 5; omega += 1) {
    Eigen::VectorXd q = p, u = s.u;
    q[model->parameter_index("omega")] = omega;
    ASSERT_TRUE(solve_collocation(*s.system, q, u).converged);
    const double d = std::abs(measure_orbit(*s.system, u, q, false).get("d"));
    EXPECT_LT(d, previous) << "omega = " << omega;
    previous = d;
  }
  GaitOptimisationProblem problem;
  problem.objective = "d";
  problem.absolute = true;
  problem.variables = {{"omega", 1.0, 5.0}};
  for (bool maximise : {true, false}) {
    problem.maximise = maximise;
    const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, {});
    ASSERT_TRUE(best.converged) << best.message;
    EXPECT_NEAR(best.variables[0], maximise ? 1.0 : 5.0, 1e-7);
    EXPECT_EQ(best.variables_at_bound, std::vector<int>{maximise ? -1 : 1});
  }
}

TEST(GaitOptimisation, AnInterruptStopsAfterTheCurrentIterationWithTheIterate) {
  const Resonance r;
  const auto& [model, p, s, problem] = r;
  std::atomic<bool> stop{true};  // as a signal handler sets it
  GaitOptimisationOptions options;
  options.interrupt = &stop;
  const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, options);
  EXPECT_EQ(best.termination, OptimisationTermination::interrupted);
  EXPECT_FALSE(best.converged);
  EXPECT_LE(best.iterations, 1);
  ASSERT_EQ(best.variables.size(), 1);
  EXPECT_NEAR(best.variables[0], 0.8, 1e-12);  // the iterate it stopped at, with its orbit
  EXPECT_EQ(best.u.size(), best.system->size());
}

// Case 7's problem (examples/case7_optimise.yaml) with an upper bound on omega of `upper`.
struct Case7 {
  std::unique_ptr<Model> model = load("nlink", {{"links", 6}, {"body_link", 1}});
  Eigen::VectorXd p = [this] {
    Eigen::VectorXd q = model->default_parameters();
    for (const char* a : {"A_1", "A_2", "A_3", "A_4", "A_5"}) q[model->parameter_index(a)] = 1.0;
    q[model->parameter_index("omega")] = 1.0;
    q[model->parameter_index("psi")] = 1.2;
    return q;
  }();
  Start s = symmetric_start(*model, p, 30, 30);
  GaitOptimisationProblem problem(double upper) const {
    GaitOptimisationProblem r;
    r.objective = "V_bar";
    r.absolute = true;
    r.variables = {{"omega", 0.2, upper}, {"psi", 0.0, 3.141592653589793}};
    return r;
  }
};

class HugeBoundTest : public ::testing::TestWithParam<double> {};

TEST_P(HugeBoundTest, FindsTheTrueOptimumOrSaysNotOptimalAndNeverLeavesTheBounds) {
  // A huge upper bound on omega once made the variable's scale (1 % of the width) and with it
  // the difference step and the objective's scale absurd: "optimal" at omega = 504 (1e20),
  // 90478 (1e6), and the model evaluated at omega = -2e303 (1e308). The true optimum is the one
  // of examples/case7_optimise.yaml (bounds [0.2, 40]): omega = 10.5429, psi = 2.01144,
  // |V_bar| = 0.1118320 (TwoParameterOptimumIsALocalMaximum confirms it by shooting).
  const double upper = GetParam();
  const Case7 c;
  const int omega = c.model->parameter_index("omega"), psi = c.model->parameter_index("psi");
  GaitOptimisationOptions options;
  int evaluations = 0, outside = 0;
  double largest = 0.0;
  options.evaluation_observer = [&](const Eigen::VectorXd& q) {
    ++evaluations;
    largest = std::max(largest, q[omega]);
    if (!(q[omega] >= 0.2 && q[omega] <= upper && q[psi] >= 0.0 && q[psi] <= 3.141592653589793)) ++outside;
  };
  const GaitOptimum best = optimise_gait(c.s.system, c.s.u, c.p, c.problem(upper), options);
  std::cout << std::setprecision(10) << "omega in [0.2, " << upper << "]: " << to_string(best.termination)
            << ", omega = " << best.variables[0] << ", psi = " << best.variables[1] << ", V_bar = " << best.objective
            << ", stationarity " << best.optimality.stationarity << ", " << evaluations << " evaluations up to omega = "
            << largest << "\n";
  EXPECT_GT(evaluations, 0);
  EXPECT_EQ(outside, 0) << "the model was evaluated outside the bounds";
  EXPECT_EQ(best.converged, best.termination == OptimisationTermination::optimal);
  if (best.converged) {
    EXPECT_TRUE(best.optimality.passed);
    EXPECT_NEAR(best.variables[0], 10.5429065, 1e-5 * 10.54);
    EXPECT_NEAR(best.variables[1], 2.01144413, 1e-5 * 2.01);
    EXPECT_NEAR(std::abs(best.objective), 0.1118319622, 1e-9);
    EXPECT_EQ(best.variables_at_bound, (std::vector<int>{0, 0}));
  } else {
    EXPECT_FALSE(best.optimality.passed && best.termination == OptimisationTermination::not_optimal) << best.message;
  }
}

INSTANTIATE_TEST_SUITE_P(GaitOptimisation, HugeBoundTest, ::testing::Values(1e20, 1e6, 1e308));

TEST(GaitOptimisation, OptimalityCheckRejectsPointsThatAreNotKktPoints) {
  // One variable x in [0.2, 1e20] of size s = x, and psi in [0, pi] (minimised J, size 0.003:
  // the point the 1e20 bound once ended at, with a psi gradient a free psi must not have).
  OptimalityPoint point;
  point.x = Eigen::Vector2d(503.95, 1.2);
  point.lower = Eigen::Vector2d(0.2, 0.0);
  point.upper = Eigen::Vector2d(1e20, 3.141592653589793);
  point.scales = Eigen::Vector2d(503.95, 1.2);
  point.objective_size = 0.003;
  point.gradient = Eigen::Vector2d(1e-12, -2e-4);
  OptimalityCheck c = check_optimality(point, 1e-5);
  EXPECT_FALSE(c.passed);
  EXPECT_NEAR(c.projected_gradient[1], 2e-4 * 1.2 / 0.003, 1e-12);  // its bound pi is farther than its scale
  EXPECT_NEAR(c.stationarity, c.projected_gradient[1], 0.0);
  EXPECT_NE(c.reason.find("variable 2"), std::string::npos) << c.reason;

  point.gradient[1] = 1e-9;  // stationary: accepted
  EXPECT_TRUE(check_optimality(point, 1e-5).passed);

  // On its lower bound x is optimal when -g points outward (g > 0), not when it points inward.
  point.x[0] = 0.2;
  point.scales[0] = 0.2;
  point.gradient[0] = 0.5;
  EXPECT_TRUE(check_optimality(point, 1e-5).passed);
  point.gradient[0] = -0.5;
  EXPECT_FALSE(check_optimality(point, 1e-5).passed);
  // Near the bound but not on it (0.1 % of its scale), an outward gradient is not enough.
  point.gradient[0] = 0.5;
  point.x[0] = 0.2002;
  c = check_optimality(point, 1e-5);
  EXPECT_FALSE(c.passed);
  EXPECT_NEAR(c.projected_gradient[0], 0.5 * 0.2002 / 0.003 * (0.0002 / 0.2002), 1e-9);

  // A constraint c(x) <= 1 active with multiplier lambda = 2: the Lagrangian's gradient
  // g + lambda dc/dx vanishes. Violated, or with the multiplier on an inactive bound: rejected.
  point.x[0] = 3.0;
  point.scales[0] = 3.0;
  point.gradient = Eigen::Vector2d(-2e-3, 0.0);
  point.constraints = Eigen::VectorXd::Constant(1, 1.0);
  point.constraint_lower = Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity());
  point.constraint_upper = Eigen::VectorXd::Constant(1, 1.0);
  point.constraint_sizes = Eigen::VectorXd::Constant(1, 1.0);
  point.constraint_gradients = Eigen::MatrixXd(1, 2);
  point.constraint_gradients << 1e-3, 0.0;
  point.multipliers = Eigen::VectorXd::Constant(1, 2.0);
  EXPECT_TRUE(check_optimality(point, 1e-5).passed) << check_optimality(point, 1e-5).reason;
  point.constraints[0] = 1.01;
  c = check_optimality(point, 1e-5);
  EXPECT_FALSE(c.passed);
  EXPECT_NEAR(c.feasibility, 0.01, 1e-12);
  point.constraints[0] = 0.5;  // inactive, yet lambda pushes on it
  c = check_optimality(point, 1e-5);
  EXPECT_FALSE(c.passed);
  EXPECT_GT(c.complementarity, 1e-5);
}

TEST(GaitOptimisation, IpoptSuccessAtANonOptimalPointIsNotOptimal) {
  // Ipopt's tolerance set to 10: Ipopt calls the start solved (its scaled KKT error is below
  // 10), but the resonance is at omega = 0.98, not at the start 0.8. The check rejects it,
  // the restarts stop there again, and the run ends not optimal with the iterate and its orbit.
  const Resonance r;
  const auto& [model, p, s, problem] = r;
  GaitOptimisationOptions options;
  options.tolerance = 10;
  const GaitOptimum best = optimise_gait(s.system, s.u, p, problem, options);
  EXPECT_EQ(best.ipopt_status, "SUCCESS");
  EXPECT_EQ(best.termination, OptimisationTermination::not_optimal) << best.message;
  EXPECT_FALSE(best.converged);
  EXPECT_FALSE(best.optimality.passed);
  EXPECT_GT(best.optimality.stationarity, options.kkt_tolerance);
  EXPECT_STREQ(to_string(best.termination), "not_optimal");
  EXPECT_EQ(best.u.size(), best.system->size());
  // The same problem at the default tolerance passes the check at the exact resonance.
  const GaitOptimum exact = optimise_gait(s.system, s.u, p, problem, {});
  EXPECT_EQ(exact.termination, OptimisationTermination::optimal) << exact.message;
  EXPECT_TRUE(exact.optimality.passed);
  EXPECT_LT(exact.optimality.stationarity, 1e-3 * options.kkt_tolerance);
}

TEST(GaitOptimisation, ProblemsThatDoNotFitTheModelAreRefused) {
  auto model = load("linear_oscillator");
  Eigen::VectorXd p = model->default_parameters();
  const Start s = symmetric_start(*model, p, 10);
  GaitOptimisationProblem problem;
  problem.objective = "V_bar";  // not a swimmer
  problem.variables = {{"omega", 0.5, 3.0}};
  EXPECT_THROW(optimise_gait(s.system, s.u, p, problem, {}), Error);
  problem.objective = "amplitude_x";
  problem.variables = {{"omega", 2.0, 3.0}};  // the start omega = 1 is outside
  EXPECT_THROW(optimise_gait(s.system, s.u, p, problem, {}), Error);
  problem.variables = {{"stiffness", 0.5, 3.0}};
  EXPECT_THROW(optimise_gait(s.system, s.u, p, problem, {}), Error);
  problem.variables = {{"omega", -1.0, 3.0}};  // omega > 0 is the model's own range
  EXPECT_THROW(optimise_gait(s.system, s.u, p, problem, {}), Error);
}

}  // namespace
}  // namespace swimcont

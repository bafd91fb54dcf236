// The simulation engine (core/simulation.hpp): exact answers on small models, then the paper's
// simulation cases on the N-link swimmer plugin (sections 3 and 5 of the paper).
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/simulation.hpp"

#include <swimcont/model_sdk.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace swimcont {
namespace {

constexpr double kPi = std::numbers::pi;

PluginLoader build_tree_loader() { return PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}); }

std::unique_ptr<Model> load(const std::string& name, const std::vector<std::pair<std::string, int64_t>>& options = {}) {
  return PluginLoader::instantiate(build_tree_loader().open(name), options);
}

// A rigid "swimmer" with a prescribed body velocity, for exact locomotion measures:
// v = (V, 0) along the body axis, angular rate Omega + c omega cos(omega t), so that
// theta(t) = Omega t + c sin(omega t). One dummy state z' = -z + cos(omega t).
struct PrescribedSwimmer {
  static constexpr const char* name = "prescribed_swimmer";
  static constexpr const char* description = "rigid body with a prescribed velocity";
  explicit PrescribedSwimmer(sdk::Declaration& d) {
    d.state({.name = "z"});
    d.forced(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                          .doc = "frequency"}));
    d.parameter({.name = "V", .default_value = 1.0, .doc = "speed"});
    d.parameter({.name = "Omega", .default_value = 0.0, .doc = "steady turning rate"});
    d.parameter({.name = "c", .default_value = 0.0, .doc = "heading oscillation amplitude"});
    d.body_velocity(d.observable({.name = "v_x"}));
    d.observable({.name = "v_y"});
    d.observable({.name = "rate"});
  }
  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = -z[0] + cos(p[0] * t);
  }
  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    using std::cos;
    g[0] = p[1];
    g[1] = S(0.0);
    g[2] = p[2] + p[3] * p[0] * cos(p[0] * t);
  }
};

std::unique_ptr<Model> prescribed_swimmer() {
  // An in-process plugin: the SDK's table, without a shared library.
  return std::make_unique<Model>(nullptr, sdk::detail::Table<PrescribedSwimmer>::table(), std::vector<int64_t>{});
}

SimulationOptions tight(long periods) {
  SimulationOptions o;
  o.max_periods = periods;
  o.convergence_tolerance = 1e-10;
  o.integrator.relative_tolerance = 1e-11;
  o.integrator.absolute_tolerance = 1e-13;
  return o;
}

TEST(Simulation, LinearOscillatorConvergesToTheExactPeriodicSolution) {
  auto model = load("linear_oscillator");
  Eigen::VectorXd p = model->default_parameters();  // omega 1, c 0.3, k 2, A 1
  const double omega = p[0], c = p[1], k = p[2], A = p[3];
  Eigen::VectorXd z0(2);
  z0 << 0.7, -0.4;
  const SimulationResult r = simulate(*model, p, z0, tight(400));
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.stop, SimulationStop::converged);
  EXPECT_LT(r.periods.back().map_change, 1e-10);
  // x(t) = Re(X e^{i omega t}), X = A / (k - omega^2 + i c omega); v = x'.
  const std::complex<double> X = A / std::complex<double>(k - omega * omega, c * omega);
  const double t_end = r.periods.back().t_end;
  const std::complex<double> phase = std::exp(std::complex<double>(0.0, omega * t_end));
  EXPECT_NEAR(r.final_state[0], (X * phase).real(), 1e-9);
  EXPECT_NEAR(r.final_state[1], (std::complex<double>(0.0, omega) * X * phase).real(), 1e-9);
  // Amplitudes |X| and omega |X| (parabola-refined extrema of 1000 samples), zero means.
  EXPECT_NEAR(r.periods.back().state_amplitude[0], std::abs(X), 1e-9);
  EXPECT_NEAR(r.periods.back().state_amplitude[1], omega * std::abs(X), 1e-9);
  EXPECT_NEAR(r.periods.back().state_mean[0], 0.0, 1e-9);
  EXPECT_NEAR(r.periods.back().state_mean[1], 0.0, 1e-9);
  // The observable is x itself: its period mean equals the state's.
  EXPECT_NEAR(r.periods.back().observable_mean[0], r.periods.back().state_mean[0], 1e-12);
  // No body velocity: no pose and no locomotion measures.
  EXPECT_FALSE(r.periods.back().has_locomotion);
  EXPECT_TRUE(std::isnan(r.periods.back().d));
}

TEST(Simulation, RunsTheRequestedPeriodsAndSamples) {
  auto model = load("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  SimulationOptions o;
  o.max_periods = 7;
  o.until_converged = false;
  o.samples_per_period = 13;
  std::vector<double> times;
  SimulationObserver observer;
  observer.on_sample = [&](double t, const Eigen::VectorXd& z, const Eigen::Vector3d&) {
    EXPECT_EQ(z.size(), 2);
    times.push_back(t);
  };
  long calls = 0;
  observer.on_period = [&](const PeriodRecord& rec) {
    EXPECT_EQ(rec.index, ++calls);
    return true;
  };
  const SimulationResult r = simulate(*model, p, Eigen::VectorXd::Zero(2), o, observer);
  const double T = model->period(p);
  EXPECT_EQ(r.periods.size(), 7u);
  EXPECT_EQ(calls, 7);
  ASSERT_EQ(times.size(), 7u * 13u + 1u);
  for (size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], T * static_cast<double>(i) / 13.0, 1e-12 * T * 7);
  EXPECT_DOUBLE_EQ(r.periods.back().t_end, 7 * T);
  // Consecutive periods join: the end of one is the start of the next.
  for (size_t k = 1; k < r.periods.size(); ++k)
    EXPECT_EQ((r.periods[k].state_start - r.periods[k - 1].state_end).norm(), 0.0);
}

TEST(Simulation, ObserverCanStopAfterAPeriod) {
  auto model = load("duffing");
  SimulationObserver observer;
  observer.on_period = [](const PeriodRecord& rec) { return rec.index < 3; };
  SimulationOptions o;
  o.max_periods = 100;
  o.until_converged = false;
  const SimulationResult r = simulate(*model, model->default_parameters(), Eigen::VectorXd::Zero(2), o, observer);
  EXPECT_EQ(r.stop, SimulationStop::stopped_by_observer);
  EXPECT_EQ(r.periods.size(), 3u);
}

TEST(Simulation, WrongInitialStateSizeIsAnError) {
  auto model = load("duffing");
  EXPECT_THROW(simulate(*model, model->default_parameters(), Eigen::VectorXd::Zero(3), SimulationOptions{}), Error);
}

TEST(Simulation, SteadyTurningGivesTheChordAndItsCurvature) {
  // theta = Omega t: the body runs on a circle of radius V / Omega. Per period, d is the chord
  // 2 (V / Omega) sin(Omega T / 2) (along the mean heading), delta_theta = Omega T.
  auto model = prescribed_swimmer();
  Eigen::VectorXd p(4);
  p << 2.0, 0.8, 0.3, 0.0;
  SimulationOptions o = tight(4);
  o.until_converged = false;
  const SimulationResult r = simulate(*model, p, Eigen::VectorXd::Zero(1), o);
  const double T = kPi, V = 0.8, Omega = 0.3;
  for (const auto& rec : r.periods) {
    ASSERT_TRUE(rec.has_locomotion);
    const double chord = 2.0 * V / Omega * std::sin(Omega * T / 2.0);
    EXPECT_NEAR(rec.d, chord, 1e-9);
    EXPECT_NEAR(rec.V_bar, chord / T, 1e-9);
    EXPECT_NEAR(rec.delta_theta, Omega * T, 1e-10);
    EXPECT_NEAR(rec.kappa, Omega * T / chord, 1e-8);
    EXPECT_NEAR(rec.theta_bar, Omega * (rec.t_start + T / 2.0), 1e-10);
  }
  // The pose itself: x = (V / Omega) sin(Omega t), y = (V / Omega)(1 - cos(Omega t)).
  const double t = r.periods.back().t_end;
  EXPECT_NEAR(r.final_pose.x(), V / Omega * std::sin(Omega * t), 1e-9);
  EXPECT_NEAR(r.final_pose.y(), V / Omega * (1.0 - std::cos(Omega * t)), 1e-9);
  EXPECT_NEAR(r.final_pose.z(), Omega * t, 1e-10);
}

TEST(Simulation, OscillatingHeadingGivesBesselDisplacement) {
  // theta = c sin(omega t): theta_bar = 0, delta_theta = 0, and the displacement per period is
  // V integral of cos(c sin(omega t)) dt = V T J0(c).
  auto model = prescribed_swimmer();
  Eigen::VectorXd p(4);
  p << 1.5, 1.2, 0.0, 0.9;
  SimulationOptions o = tight(2);
  o.until_converged = false;
  const SimulationResult r = simulate(*model, p, Eigen::VectorXd::Zero(1), o);
  const double T = 2.0 * kPi / 1.5;
  for (const auto& rec : r.periods) {
    EXPECT_NEAR(rec.theta_bar, 0.0, 1e-10);
    EXPECT_NEAR(rec.delta_theta, 0.0, 1e-10);
    EXPECT_NEAR(rec.d, 1.2 * T * std::cyl_bessel_j(0.0, 0.9), 1e-9);
  }
}

// --- The paper's simulation cases on the N-link swimmer ------------------------------------

struct SwimmerRun {
  std::unique_ptr<Model> model;
  SimulationResult result;
};

SwimmerRun run_swimmer(int links, const std::vector<std::pair<std::string, double>>& parameters,
                       const std::vector<double>& initial_state, long periods = 2000) {
  SwimmerRun run;
  run.model = load("nlink", {{"links", links}});
  Eigen::VectorXd p = run.model->default_parameters();
  for (const auto& [name, value] : parameters) p[run.model->parameter_index(name)] = value;
  const Eigen::VectorXd z0 = Eigen::Map<const Eigen::VectorXd>(initial_state.data(),
                                                               static_cast<Eigen::Index>(initial_state.size()));
  run.result = simulate(*run.model, p, z0, tight(periods));
  return run;
}

// Paper eq. (case 1): tau_1 = 0.5 sin t - phi_1, tau_2 = 0.5 cos t - phi_2, from phi = (2, 0).
TEST(PaperCases, Case1ConvergesToSymmetricOscillations) {
  const auto run = run_swimmer(3, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0.5}, {"k_1", 1}, {"k_2", 1},
                                   {"gamma_2", kPi / 2}}, {2.0, 0.0});
  ASSERT_TRUE(run.result.converged);
  const auto& last = run.result.periods.back();
  EXPECT_NEAR(last.state_mean[0], 0.0, 1e-6);
  EXPECT_NEAR(last.state_mean[1], 0.0, 1e-6);
  // Symmetric oscillations swim straight: no net rotation.
  EXPECT_NEAR(last.delta_theta, 0.0, 1e-8);
  EXPECT_GT(std::abs(last.d), 1e-3);
}

// Case 2: joint 2 passive (A_2 = 0); symmetric again, with a much smaller |d| than case 1.
TEST(PaperCases, Case2ConvergesToSymmetricOscillationsWithSmallerDisplacement) {
  const auto case2 = run_swimmer(3, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0}, {"k_1", 1}, {"k_2", 1}}, {2.0, 0.0});
  const auto case1 = run_swimmer(3, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0.5}, {"k_1", 1}, {"k_2", 1},
                                     {"gamma_2", kPi / 2}}, {2.0, 0.0});
  ASSERT_TRUE(case2.result.converged);
  const auto& last = case2.result.periods.back();
  EXPECT_NEAR(last.state_mean[0], 0.0, 1e-6);
  EXPECT_NEAR(last.state_mean[1], 0.0, 1e-6);
  EXPECT_LT(std::abs(last.d), std::abs(case1.result.periods.back().d));
}

// Case 3: k_1 = 0; the symmetric orbit is unstable, and the swimmer folds: mean (pi, 0) from
// (-1.88, 0.0189), mean (-pi, 0) from (-2.5, -2).
TEST(PaperCases, Case3FoldsToMeanPlusPi) {
  const auto run = run_swimmer(3, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0}, {"k_1", 0}, {"k_2", 1}}, {-1.88, 0.0189});
  ASSERT_TRUE(run.result.converged);
  const auto& last = run.result.periods.back();
  EXPECT_NEAR(last.state_mean[0], kPi, 1e-6);
  EXPECT_NEAR(last.state_mean[1], 0.0, 1e-6);
}

TEST(PaperCases, Case3FoldsToMeanMinusPi) {
  const auto run = run_swimmer(3, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0}, {"k_1", 0}, {"k_2", 1}}, {-2.5, -2.0});
  ASSERT_TRUE(run.result.converged);
  const auto& last = run.result.periods.back();
  EXPECT_NEAR(last.state_mean[0], -kPi, 1e-6);
  EXPECT_NEAR(last.state_mean[1], 0.0, 1e-6);
}

std::vector<std::pair<std::string, double>> six_link_parameters(double psi, const std::vector<double>& A) {
  std::vector<std::pair<std::string, double>> p{{"omega", 1.0}, {"psi", psi}};
  for (int i = 1; i <= 5; ++i) {
    p.emplace_back("A_" + std::to_string(i), A[static_cast<size_t>(i - 1)]);
    p.emplace_back("k_" + std::to_string(i), 1.0);
  }
  return p;
}

// Case 7: six links, every joint forced, phase lag psi = pi/5: the amplitude is smallest at
// joint 3 and grows towards both ends.
TEST(PaperCases, Case7AmplitudeSmallestInTheMiddle) {
  const auto run = run_swimmer(6, six_link_parameters(kPi / 5, {1, 1, 1, 1, 1}), {0, 0, 0, 0, 0});
  ASSERT_TRUE(run.result.converged);
  const Eigen::VectorXd a = run.result.periods.back().state_amplitude;
  EXPECT_LT(a[2], a[1]);
  EXPECT_LT(a[1], a[0]);
  EXPECT_LT(a[2], a[3]);
  EXPECT_LT(a[3], a[4]);
  EXPECT_LT(run.result.periods.back().state_mean.cwiseAbs().maxCoeff(), 1e-6);
}

// Case 8: only joint 1 forced: the amplitudes decrease from head to tail.
TEST(PaperCases, Case8AmplitudeDecreasesFromHeadToTail) {
  const auto run = run_swimmer(6, six_link_parameters(0.0, {1, 0, 0, 0, 0}), {0, 0, 0, 0, 0});
  ASSERT_TRUE(run.result.converged);
  const Eigen::VectorXd a = run.result.periods.back().state_amplitude;
  for (int i = 0; i + 1 < 5; ++i) EXPECT_GT(a[i], a[i + 1]) << "joints " << i + 1 << " and " << i + 2;
  EXPECT_LT(run.result.periods.back().state_mean.cwiseAbs().maxCoeff(), 1e-6);
}

// Scallop theorem: one joint gives reciprocal strokes, so once periodic the two-link swimmer
// does not move. The residual is set by the map convergence (1e-10) and the integration error.
TEST(PaperCases, TwoLinkSwimmerDoesNotSwim) {
  const auto run = run_swimmer(2, {{"omega", 1}, {"A_1", 0.5}, {"k_1", 1}}, {1.0});
  ASSERT_TRUE(run.result.converged);
  const auto& last = run.result.periods.back();
  EXPECT_GT(last.state_amplitude[0], 0.1);  // it does flap
  EXPECT_LT(std::abs(last.d), 1e-9);
  EXPECT_LT(std::abs(last.delta_theta), 1e-9);
}

}  // namespace
}  // namespace swimcont

// Reliability of time integration (core/ode_integrator.hpp, core/simulation.hpp,
// core/starting_orbit.hpp) and of the commands built on it: periods double precision cannot
// resolve are refused at their key or computed, never a crash; an interrupt flag stops an
// integration between steps; the step budget integrator.max_steps counts per output interval
// (docs/user-guide.md) and, exceeded, names its key.
#include "cli_helpers.hpp"

#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"
#include "core/simulation.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

namespace swimcont {
namespace {

using namespace swimcont_test;
constexpr double kPi = std::numbers::pi;

std::unique_ptr<Model> load(const std::string& name, const std::vector<std::pair<std::string, int64_t>>& options = {}) {
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open(name), options);
}

// --- The integrator ---------------------------------------------------------------------------

// y' = omega cos(omega t), y(0) = 0: y = sin(omega t), on one period sampled 1000 times. With
// omega = 1e14 the sample spacing (6e-17) is below the absolute epsilon Boost.Odeint compared
// times with; that read the dense output before its first step (a segfault in `simulate`).
TEST(Integrator, PeriodsFarBelowOneAreSampledInsideTheirSteps) {
  for (double omega : {1e14, 1e200, 1e-3}) {
    const double T = 2 * kPi / omega;
    std::vector<double> times(1001);
    for (int j = 0; j <= 1000; ++j) times[j] = T * j / 1000.0;
    OdeSystem system = [&](double t, const double*, double* dy) { dy[0] = omega * std::cos(omega * t); };
    Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
    std::vector<double> seen;
    double worst = 0.0;
    const IntegrationOutcome outcome = integrate(system, y, times, [&](double t, const Eigen::VectorXd& s) {
      seen.push_back(t);
      worst = std::max(worst, std::abs(s[0] - std::sin(omega * t)));
    });
    EXPECT_EQ(outcome, IntegrationOutcome::completed);
    EXPECT_EQ(seen, times) << "omega " << omega;
    EXPECT_LT(worst, 1e-8) << "omega " << omega;  // tolerances 1e-10 relative, 1e-12 absolute
    EXPECT_NEAR(y[0], 0.0, 1e-8) << "omega " << omega;
  }
}

TEST(Integrator, InterruptFlagStopsBetweenSteps) {
  // A long integration whose right-hand side raises the flag after 100 evaluations: it must stop
  // within the step under way (dopri5: 6 evaluations a step, a few rejected trials at most).
  std::atomic<bool> flag{false};
  long evaluations = 0;
  OdeSystem system = [&](double t, const double* y, double* dy) {
    dy[0] = std::cos(t) - 0.1 * y[0];
    if (++evaluations == 100) flag = true;
  };
  std::vector<double> times{0.0, 1e6};
  IntegratorOptions options;
  options.interrupt = &flag;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  int outputs = 0;
  const IntegrationOutcome outcome =
      integrate(system, y, times, [&](double, const Eigen::VectorXd&) { ++outputs; }, options);
  EXPECT_EQ(outcome, IntegrationOutcome::interrupted);
  EXPECT_LE(evaluations, 100 + 60);
  EXPECT_EQ(outputs, 1);  // t = 0 only
  EXPECT_TRUE(y.allFinite());
  // Without the flag raised the same integration completes.
  flag = false;
  evaluations = 200;  // never hits 100 again
  y.setZero();
  times = {0.0, 100.0};
  EXPECT_EQ(integrate(system, y, times, nullptr, options), IntegrationOutcome::completed);
}

TEST(Integrator, StepBudgetCountsBetweenOutputTimes) {
  // y' = cos(t) over 100 periods takes thousands of steps; 1000 between two outputs are
  // plenty for one period, not for all of them.
  OdeSystem system = [](double t, const double*, double* dy) { dy[0] = std::cos(t); };
  IntegratorOptions options;
  options.max_steps = 1000;
  std::vector<double> every_period;
  for (int k = 0; k <= 100; ++k) every_period.push_back(2 * kPi * k);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(integrate(system, y, every_period, nullptr, options), IntegrationOutcome::completed);
  EXPECT_NEAR(y[0], 0.0, 1e-8);
  y.setZero();
  try {
    integrate(system, y, {0.0, 200 * kPi}, nullptr, options);
    FAIL() << "100 periods in one output interval of 1000 steps";
  } catch (const StepBudgetExceeded& e) {
    EXPECT_EQ(e.max_steps(), 1000);
    EXPECT_EQ(e.from(), 0.0);
    EXPECT_EQ(e.to(), 200 * kPi);
  }
}

// --- Simulation ------------------------------------------------------------------------------

TEST(Simulation, InterruptMidPeriodKeepsTheCompletedPeriods) {
  auto model = load("linear_oscillator");
  std::atomic<bool> flag{false};
  SimulationOptions options;
  options.max_periods = 50;
  options.until_converged = false;
  options.samples_per_period = 10;
  options.integrator.interrupt = &flag;
  int samples = 0;
  SimulationObserver observer;
  // The flag goes up at the 5th trajectory sample of period 3 (samples 0..20 are periods 1, 2).
  observer.on_sample = [&](double, const Eigen::VectorXd&, const Eigen::Vector3d&) {
    if (++samples == 1 + 2 * 10 + 5) flag = true;
  };
  const SimulationResult r =
      simulate(*model, model->default_parameters(), Eigen::VectorXd::Zero(model->state_dimension()), options, observer);
  EXPECT_EQ(r.stop, SimulationStop::interrupted);
  EXPECT_STREQ(to_string(r.stop), "interrupted");
  ASSERT_EQ(r.periods.size(), 2u);
  EXPECT_EQ(r.periods.back().index, 2);
  EXPECT_EQ(samples, 1 + 2 * 10 + 5);  // nothing after the flag
}

TEST(Simulation, TimeGridsDoublePrecisionCannotCarryAreRefused) {
  EXPECT_TRUE(check_time_grid(2 * kPi, 200, 1000).ok());
  EXPECT_TRUE(check_time_grid(2 * kPi / 1e14, 1, 1000).ok());
  EXPECT_TRUE(check_time_grid(2 * kPi / 1e-200, 1e9, 1000).ok());
  EXPECT_EQ(check_time_grid(2 * kPi / 1e-308, 1, 1000).problem, TimeGridProblem::period_not_finite);
  EXPECT_EQ(check_time_grid(2 * kPi / 1e300, 1, 1000).problem, TimeGridProblem::spacing_underflow);
  EXPECT_EQ(check_time_grid(2 * kPi / 1e-295, 1e9, 1000).problem, TimeGridProblem::end_time_overflow);
  EXPECT_EQ(check_time_grid(2 * kPi, 1e13, 1000).problem, TimeGridProblem::unresolved);
  const auto model = load("linear_oscillator");
  Eigen::VectorXd p = model->default_parameters();
  p[model->frequency_parameter()] = 1e-308;
  SimulationOptions options;
  EXPECT_THROW(simulate(*model, p, Eigen::VectorXd::Zero(model->state_dimension()), options), Error);
}

// --- The start transient ---------------------------------------------------------------------

TEST(StartTransient, StepBudgetIsPerPeriod) {
  // 1000 periods of the linear oscillator need far more than 2000 steps in all, a few hundred each.
  auto model = load("linear_oscillator");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem system(*model, CollocationMesh(20, 4, 1.0), OrbitSymmetry::none);
  IntegratorOptions options;
  options.max_steps = 2000;
  const Eigen::VectorXd u = orbit_from_initial_state(system, p, Eigen::VectorXd::Zero(model->state_dimension()), 1000, options);
  EXPECT_TRUE(u.allFinite());
  // The same end state as one interval over the whole transient with an ample budget.
  IntegratorOptions ample;
  const Flow flow = integrate_flow(*model, p, Eigen::VectorXd::Zero(model->state_dimension()), 0.0,
                                   1000 * model->period(p), false, ample);
  EXPECT_EQ((u.head(model->state_dimension()) - flow.state).cwiseAbs().maxCoeff(), 0.0);
  // A budget too small for one period fails, typed.
  options.max_steps = 3;
  EXPECT_THROW(orbit_from_initial_state(system, p, Eigen::VectorXd::Zero(model->state_dimension()), 10, options),
               StepBudgetExceeded);
}

// --- Through the binary ----------------------------------------------------------------------

class IntegratorCli : public CliTest {};

TEST_F(IntegratorCli, OmegaOf1e14IsSimulated) {
  write("fast.yaml",
        "model: {plugin: nlink, options: {links: 3}, parameters: {omega: 1e14, A_1: 0.5}}\n"
        "simulate: {periods: 1, samples_per_period: 1}\noutput: out\n");
  const RunResult r = run({"simulate", "fast.yaml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_json(dir_ / "out" / "manifest.json")["status"], "completed");
  const auto summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_NEAR(summary["period"].get<double>(), 2 * kPi / 1e14, 1e-12 * 2 * kPi / 1e14);
  EXPECT_EQ(summary["periods_run"], 1);
  // The forcing has no time to move a swimmer of unit drag: |phi| ~ A / omega.
  for (const auto& v : summary["final_state"]) EXPECT_LT(std::abs(v.get<double>()), 1e-12);
  EXPECT_EQ(count_lines(read_file(dir_ / "out" / "trajectory.csv")), 3u);
}

TEST_F(IntegratorCli, OmegaWhosePeriodOverflowsIsRefusedAtItsKey) {
  write("slow.yaml",
        "model: {plugin: nlink, options: {links: 3}, parameters: {omega: 1e-308, A_1: 0.5}}\n"
        "simulate: {periods: 1, samples_per_period: 1}\noutput: out\n");
  expect_one_config_error(run({"simulate", "slow.yaml"}), 2, "slow.yaml:1:65: key 'model.parameters.omega'",
                          "is not a finite positive number in double precision", dir_ / "out");
  write("tiny.yaml",
        "model: {plugin: nlink, options: {links: 3}, parameters: {omega: 1e300, A_1: 0.5}}\n"
        "simulate: {periods: 1, samples_per_period: 1}\noutput: out\n");
  expect_one_config_error(run({"simulate", "tiny.yaml"}), 2, "tiny.yaml:1:65: key 'model.parameters.omega'",
                          "too close to the smallest double", dir_ / "out");
}

TEST_F(IntegratorCli, ContinueStartRefusesAnOverflowingPeriodAtItsKey) {
  // The start transient of `continue` (core/starting_orbit): continued in A_1, omega fixed.
  write("c.yaml",
        "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 1e-308, A_1: 0.5}\n"
        "continue:\n  parameter: A_1\n  range: [0.1, 1]\noutput: out\n");
  expect_one_config_error(run({"continue", "c.yaml"}), 2, "c.yaml:4:23: key 'model.parameters.omega'",
                          "is not a finite positive number in double precision", dir_ / "out");
}

TEST_F(IntegratorCli, ContinueStartStepBudgetNamesItsKey) {
  write("c.yaml",
        "model:\n  plugin: linear_oscillator\ncontinue:\n  parameter: omega\n  range: [0.5, 2]\n"
        "  start: {transient_periods: 5, integrator: {max_steps: 3}}\noutput: out\n");
  // A valid budget this model exhausts: a run failure (exit 1) at its key, not an input error.
  expect_one_config_error(run({"continue", "c.yaml"}), 1,
                          "c.yaml:6:57: key 'continue.start.integrator.max_steps'",
                          "raise start.integrator.max_steps", dir_ / "out");
}

TEST_F(IntegratorCli, LongTransientStaysWithinAPerPeriodBudget) {
  // 20000 periods at a budget of 500 steps: per period (as documented) that is ample; over the
  // whole transient, as it once was counted, it failed.
  write("c.yaml",
        "model:\n  plugin: linear_oscillator\ncontinue:\n  parameter: omega\n  range: [0.9, 1.1]\n"
        "  max_points: 3\n  start: {transient_periods: 20000, integrator: {max_steps: 500}}\noutput: out\n");
  const RunResult r = run({"continue", "c.yaml"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "max_steps")) << r.err;
}

TEST_F(IntegratorCli, SimulateStepBudgetNamesItsKey) {
  // The stiff swimmer below needs thousands of steps per output sample.
  write("s.yaml",
        "model: {plugin: nlink, options: {links: 3}, parameters: {omega: 1, A_1: 1e6, A_2: 1e6, k_1: 1, k_2: 1}}\n"
        "simulate: {periods: 3, integrator: {max_steps: 100}}\noutput: out\n");
  const RunResult r = run({"simulate", "s.yaml"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "simulate.integrator.max_steps")) << r.err;
  const auto manifest = read_json(dir_ / "out" / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
}

TEST_F(IntegratorCli, SigtermStopsAStiffPeriodWithinASecond) {
  // A_1 = A_2 = 1e6 with k = 1: one period takes minutes of tiny steps. The signal is polled
  // between steps, so it is honoured long before the period ends.
  write("stiff.yaml",
        "model: {plugin: nlink, options: {links: 3}, parameters: {omega: 1, A_1: 1e6, A_2: 1e6, k_1: 1, k_2: 1}}\n"
        "simulate: {periods: 10, until_converged: false}\noutput: out\n");
  const pid_t pid = start({"simulate", "stiff.yaml"});
  ASSERT_TRUE(wait_for_file(dir_ / "out" / "manifest.json", 20.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto signalled = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const RunResult r = finish(pid);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  EXPECT_LT(seconds, 2.0);
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.err;
  const auto manifest = read_json(dir_ / "out" / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted") << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "out" / "periods.csv"));
  ASSERT_TRUE(fs::exists(dir_ / "out" / "trajectory.csv"));
  // No period completed; the trajectory holds t = 0 and the samples reached within period 1.
  EXPECT_EQ(count_lines(read_file(dir_ / "out" / "periods.csv")), 1u);
  const std::string trajectory = read_file(dir_ / "out" / "trajectory.csv");
  EXPECT_GE(count_lines(trajectory), 2u);
  EXPECT_LT(count_lines(trajectory), 102u);
}

}  // namespace
}  // namespace swimcont

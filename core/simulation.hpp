// Time simulation of a forced model, period by period: the engine of `swimcont simulate`.
//
// The model z' = f(t, z, p) is integrated (core/ode_integrator.hpp) one forcing period
// T = 2 pi / omega at a time, from t = 0, for a number of periods or until the period map
// z_k = z(kT) has converged (max |z_k - z_{k-1}| < tolerance). Generic: the only thing it
// knows of swimmers is the ABI's body-velocity observable. When the model has one
// (Model::body_velocity_observable() >= 0, observables (v_x, v_y, angular rate) in body
// coordinates), the pose q = (x, y, theta) is integrated alongside, q' = Rot(theta) v
// (paper eq. 3), from q(0) = 0, and every period yields the locomotion measures of the
// paper's section 4 (docs/theory.md section 9): theta_bar (period mean of theta, by an appended
// quadrature state), d = Delta r . (cos theta_bar, sin theta_bar), V_bar = d / T,
// delta_theta = theta(end) - theta(start) and kappa = delta_theta / d.
#pragma once

#include "core/model.hpp"
#include "core/ode_integrator.hpp"

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace swimcont {

struct SimulationOptions {
  long max_periods = 200;
  bool until_converged = true;
  double convergence_tolerance = 1e-9;  // on max_i |z_i(kT) - z_i((k-1)T)|
  int samples_per_period = 100;         // trajectory samples handed to on_sample per period
  // Samples per period for the amplitudes, at least this many (a multiple of samples_per_period
  // so that trajectory samples are a subset); the extrema are refined by a parabola through
  // the three samples around each, so the amplitude error is far below (pi / M)^2.
  int statistics_samples_per_period = 1000;
  // false: SimulationResult::periods keeps the last period only (long runs stream their records
  // through SimulationObserver::on_period instead of holding them all).
  bool keep_all_periods = true;
  IntegratorOptions integrator;

  // The period and sample counts at least 1, a positive convergence tolerance (the integrator's
  // rules are IntegratorOptions'; validate() reports them as "integrator.<field>").
  static std::span<const FieldRule<SimulationOptions>> field_rules();
  std::vector<SettingsViolation> validate() const;
};

// What one period [t_start, t_end] of the simulation produced.
struct PeriodRecord {
  long index = 0;  // 1 for the first period
  double t_start = 0.0, t_end = 0.0;
  Eigen::VectorXd state_start, state_end;
  // Whole turns of each angle state over the period, round((end - start) / P_i) (0 for the other
  // states): a rotating orbit's winding once settled (docs/theory.md section 12).
  Eigen::VectorXi winding;
  double map_change = 0.0;  // max |state_end - state_start - winding offset| (z and z + P_i e_i are one point)
  Eigen::VectorXd state_mean, state_amplitude;  // mean (exact quadrature) and (max - min) / 2
  Eigen::VectorXd observable_mean;
  // Locomotion measures; NaN when the model has no body velocity (kappa also NaN when d = 0).
  bool has_locomotion = false;
  Eigen::Vector3d pose_start = Eigen::Vector3d::Zero(), pose_end = Eigen::Vector3d::Zero();
  double d = std::numeric_limits<double>::quiet_NaN();
  double V_bar = std::numeric_limits<double>::quiet_NaN();
  double theta_bar = std::numeric_limits<double>::quiet_NaN();
  double delta_theta = std::numeric_limits<double>::quiet_NaN();
  double kappa = std::numeric_limits<double>::quiet_NaN();
};

// interrupted: IntegratorOptions::interrupt was set mid-period; the periods before it are complete.
enum class SimulationStop { converged, period_limit, stopped_by_observer, interrupted };
const char* to_string(SimulationStop stop);

// Whether the output times t = k T + j T / M of `periods` periods with M samples each can be
// computed in double precision (docs/user-guide.md, ranges of `simulate`): the period finite,
// the sample spacing T / M a normal number with 1e3 eps * (smallest normal) / eps headroom for
// the steps below it, the end time periods * T at most 1e300, and the times distinct
// (periods * M at most 1 / (1e3 eps), so that spacing / ulp(t_end) >= 1e3).
enum class TimeGridProblem { none, period_not_finite, spacing_underflow, end_time_overflow, unresolved };
struct TimeGridCheck {
  TimeGridProblem problem = TimeGridProblem::none;
  std::string reason;  // for people: what is wrong and what to change; empty when none
  bool ok() const { return problem == TimeGridProblem::none; }
};
TimeGridCheck check_time_grid(double period, double periods, double samples_per_period);

struct SimulationResult {
  std::vector<PeriodRecord> periods;  // every period, or the last one (keep_all_periods = false)
  double period = 0.0;  // T
  // interrupted: final_state is the state where the integration stopped, inside the period
  // after the last one in `periods`.
  bool converged = false;  // the last period's map_change is below the tolerance
  SimulationStop stop = SimulationStop::period_limit;
  Eigen::VectorXd final_state;
  Eigen::Vector3d final_pose = Eigen::Vector3d::Zero();
};

struct SimulationObserver {
  // Each trajectory sample: time, state and pose (zero when the model has no body velocity).
  // Called at t = 0 and then samples_per_period times per period (the period's end included).
  std::function<void(double t, const Eigen::VectorXd& state, const Eigen::Vector3d& pose)> on_sample;
  // After each period; returning false stops the simulation there (an interrupt, for example).
  std::function<bool(const PeriodRecord&)> on_period;
};

// True when the model has a planar body velocity, so that the pose is integrated.
bool has_planar_body_velocity(const Model& model);

// Runs the simulation from z(0) = initial_state. Throws NumericalError or ModelEvaluationError
// when the integration fails; the periods completed before reached on_period already.
SimulationResult simulate(const Model& model, const Eigen::VectorXd& parameters, const Eigen::VectorXd& initial_state,
                          const SimulationOptions& options, const SimulationObserver& observer = {});

}  // namespace swimcont

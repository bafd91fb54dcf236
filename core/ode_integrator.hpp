// Time integration: an adaptive Dormand-Prince 5(4) method with dense output, from
// Boost.Odeint (a well-kept, header-only library in Debian's libboost-dev), so that output
// times never shorten the steps. Used by `simulate`, by shooting and by the Floquet checks.
#pragma once

#include "core/errors.hpp"
#include "core/model.hpp"
#include "core/settings_rules.hpp"

#include <Eigen/Core>

#include <atomic>
#include <functional>
#include <span>
#include <vector>

namespace swimcont {

struct IntegratorOptions {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  double initial_step = 1e-3;
  // Steps allowed between two consecutive output times (docs/user-guide.md, integrator.max_steps);
  // beyond it the integration fails with StepBudgetExceeded.
  long max_steps = 50'000'000;
  // Polled between steps (core knows nothing of signals: the caller passes its flag). When it is
  // set, integrate() stops after the current step and returns IntegrationOutcome::interrupted.
  const std::atomic<bool>* interrupt = nullptr;

  // Tolerances positive (the relative one below 1), a positive first step, max_steps >= 1.
  static std::span<const FieldRule<IntegratorOptions>> field_rules();
  std::vector<SettingsViolation> validate() const;
};

enum class IntegrationOutcome { completed, interrupted };

// More than max_steps steps between two output times: the caller names its budget's key.
class StepBudgetExceeded : public NumericalError {
 public:
  StepBudgetExceeded(long max_steps, double from, double to);
  long max_steps() const { return max_steps_; }
  double from() const { return from_; }  // the last output time reached
  double to() const { return to_; }      // the output time not reached
 private:
  long max_steps_;
  double from_, to_;
};

// The flag of IntegratorOptions::interrupt was set where no partial result can be returned
// (integrate_flow, the transient of a starting orbit).
class IntegrationInterrupted : public Error {
 public:
  using Error::Error;
};

// y' = F(t, y) on plain arrays.
using OdeSystem = std::function<void(double t, const double* y, double* dydt)>;
// Called at each requested output time with the state there.
using OdeObserver = std::function<void(double t, const Eigen::VectorXd& y)>;

// Integrates from (times.front(), y) through the increasing output times; y ends at times.back()
// (completed) or, when options.interrupt was set, at the time the integration stopped
// (interrupted: the observer has seen the output times up to there). Throws StepBudgetExceeded
// when more than max_steps steps lie between two output times, NumericalError when the step size
// collapses or stops advancing the time.
IntegrationOutcome integrate(const OdeSystem& system, Eigen::VectorXd& y, const std::vector<double>& times,
                             const OdeObserver& observer, const IntegratorOptions& options = {});

// The model's flow z(t1) from z(t0) = z0, with the monodromy dz(t1)/dz0 when asked
// (integrating the variational equations Y' = f_z Y, Y(t0) = I, alongside). Throws
// IntegrationInterrupted when options.interrupt is set before the end.
struct Flow {
  Eigen::VectorXd state;
  Eigen::MatrixXd sensitivity;  // empty unless requested
};
Flow integrate_flow(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0, double t0, double t1,
                    bool with_sensitivity, const IntegratorOptions& options = {});

}  // namespace swimcont

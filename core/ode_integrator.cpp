#include "core/ode_integrator.hpp"

#include "core/errors.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace swimcont {

namespace odeint = boost::numeric::odeint;
using StateVector = std::vector<double>;

namespace {
std::string time_text(double t) {
  std::ostringstream s;
  s.precision(10);
  s << t;
  return s.str();
}
}  // namespace

StepBudgetExceeded::StepBudgetExceeded(long max_steps, double from, double to)
    : NumericalError("time integration needed more than " + std::to_string(max_steps) +
                     " steps between the output times t = " + time_text(from) + " and t = " + time_text(to)),
      max_steps_(max_steps),
      from_(from),
      to_(to) {}

// The loop of Boost.Odeint's integrate_times for dense-output steppers, step for step (so the
// numbers are those of integrate_times), with three changes:
//  - an output time counts as reached within eps * min(1, max |t|) of the stepper's time, not
//    within the absolute eps (2.2e-16) of Boost's less_eq_with_sign: with a period below ~1e-13
//    (omega ~ 1e14) the absolute rule took output times before the first step, reading the
//    dense output's uninitialised interval (a crash), and interpolated outside the step;
//  - the step budget is counted between output times and reported with a typed error;
//  - the interrupt flag is polled before every step.
IntegrationOutcome integrate(const OdeSystem& system, Eigen::VectorXd& y, const std::vector<double>& times,
                             const OdeObserver& observer, const IntegratorOptions& options) {
  if (times.empty()) return IntegrationOutcome::completed;
  if (times.front() == times.back()) {  // nothing to integrate (odeint would step anyway)
    if (observer)
      for (double t : times) observer(t, y);
    return IntegrationOutcome::completed;
  }
  for (double t : times)
    if (!std::isfinite(t))
      throw NumericalError("time integration: the output time " + time_text(t) + " is not finite");
  StateVector x(y.data(), y.data() + y.size());
  auto rhs = [&](const StateVector& s, StateVector& ds, double t) { system(t, s.data(), ds.data()); };
  Eigen::VectorXd out(y.size());
  auto observe = [&](const StateVector& s, double t) {
    if (observer) {
      out = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
      observer(t, out);
    }
  };
  auto stepper = odeint::make_dense_output(options.absolute_tolerance, options.relative_tolerance,
                                           odeint::runge_kutta_dopri5<StateVector>());
  const double last = times.back();
  const double reach = std::numeric_limits<double>::epsilon() *
                       std::min(1.0, std::max(std::abs(times.front()), std::abs(last)));
  auto reached = [&](double t) { return t - stepper.current_time() <= reach; };

  try {
    stepper.initialize(x, times.front(), options.initial_step);
    observe(x, times.front());
    size_t next = 1;
    long steps = 0;  // since the last output time
    bool stepped = false;
    while (next < times.size()) {
      while (next < times.size() && reached(times[next])) {
        // Before the first step the dense output has no interval: the time is the start's.
        if (stepped) stepper.calc_state(times[next], x);
        observe(x, times[next]);
        ++next;
        steps = 0;
      }
      if (next == times.size()) break;
      if (options.interrupt && options.interrupt->load(std::memory_order_relaxed)) {
        const StateVector& now = stepper.current_state();
        y = Eigen::Map<const Eigen::VectorXd>(now.data(), static_cast<Eigen::Index>(now.size()));
        return IntegrationOutcome::interrupted;
      }
      if (steps++ >= options.max_steps) throw StepBudgetExceeded(options.max_steps, times[next - 1], times[next]);
      const double before = stepper.current_time();
      if (stepper.current_time() + stepper.current_time_step() - last <= reach) {
        stepper.do_step(rhs);
      } else {  // the last step, ending exactly on the end point (as integrate_times does)
        stepper.initialize(stepper.current_state(), stepper.current_time(), last - stepper.current_time());
        stepper.do_step(rhs);
      }
      stepped = true;
      if (!(stepper.current_time() > before))
        throw NumericalError("time integration: the step size " + time_text(stepper.current_time_step()) +
                             " no longer advances the time t = " + time_text(before));
    }
  } catch (const odeint::step_adjustment_error& e) {
    throw NumericalError(std::string("time integration failed: ") + e.what());
  } catch (const odeint::no_progress_error& e) {
    throw NumericalError(std::string("time integration made no progress: ") + e.what());
  }
  y = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  return IntegrationOutcome::completed;
}

Flow integrate_flow(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0, double t0, double t1,
                    bool with_sensitivity, const IntegratorOptions& options) {
  const int n = model.state_dimension();
  const int dim = with_sensitivity ? n + n * n : n;
  Eigen::VectorXd y(dim);
  y.head(n) = z0;
  if (with_sensitivity) Eigen::Map<Eigen::MatrixXd>(y.data() + n, n, n).setIdentity();
  Eigen::MatrixXd fz(n, n);
  OdeSystem system = [&](double t, const double* s, double* ds) {
    model.rhs(t, s, p.data(), ds);
    if (!with_sensitivity) return;
    model.jacobian_state(t, s, p.data(), fz.data());
    Eigen::Map<Eigen::MatrixXd>(ds + n, n, n).noalias() = fz * Eigen::Map<const Eigen::MatrixXd>(s + n, n, n);
  };
  if (integrate(system, y, {t0, t1}, nullptr, options) == IntegrationOutcome::interrupted)
    throw IntegrationInterrupted("time integration interrupted at t in [" + time_text(t0) + ", " + time_text(t1) + "]");
  Flow flow{y.head(n), {}};
  if (with_sensitivity) flow.sensitivity = Eigen::Map<const Eigen::MatrixXd>(y.data() + n, n, n);
  return flow;
}

std::span<const FieldRule<IntegratorOptions>> IntegratorOptions::field_rules() {
  using S = IntegratorOptions;
  static const FieldRule<S> rules[] = {
      {"relative_tolerance", &S::relative_tolerance, greater_than(0).below(1)},
      {"absolute_tolerance", &S::absolute_tolerance, greater_than(0)},
      {"initial_step", &S::initial_step, greater_than(0)},
      {"max_steps", &S::max_steps, at_least(1).at_most(2e9)},
  };
  return rules;
}

std::vector<SettingsViolation> IntegratorOptions::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  return out;
}

}  // namespace swimcont

#include "core/ode_integrator.hpp"

#include "core/errors.hpp"

#include <boost/numeric/odeint.hpp>

#include <string>

namespace swimcont {

namespace odeint = boost::numeric::odeint;
using StateVector = std::vector<double>;

void integrate(const OdeSystem& system, Eigen::VectorXd& y, const std::vector<double>& times,
               const OdeObserver& observer, const IntegratorOptions& options) {
  if (times.empty()) return;
  if (times.front() == times.back()) {  // nothing to integrate (odeint would step anyway)
    if (observer)
      for (double t : times) observer(t, y);
    return;
  }
  StateVector x(y.data(), y.data() + y.size());
  long steps = 0;
  auto rhs = [&](const StateVector& s, StateVector& ds, double t) {
    system(t, s.data(), ds.data());
  };
  Eigen::VectorXd out(y.size());
  auto obs = [&](const StateVector& s, double t) {
    ++steps;
    if (observer) {
      out = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
      observer(t, out);
    }
  };
  auto stepper = odeint::make_dense_output(options.absolute_tolerance, options.relative_tolerance,
                                           odeint::runge_kutta_dopri5<StateVector>());
  try {
    odeint::integrate_times(stepper, rhs, x, times.begin(), times.end(), options.initial_step, obs,
                            odeint::max_step_checker(static_cast<int>(std::min<long>(options.max_steps, 2'000'000'000))));
  } catch (const odeint::step_adjustment_error& e) {
    throw NumericalError(std::string("time integration failed: ") + e.what());
  } catch (const odeint::no_progress_error& e) {
    throw NumericalError(std::string("time integration made no progress: ") + e.what());
  }
  y = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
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
  integrate(system, y, {t0, t1}, nullptr, options);
  Flow flow{y.head(n), {}};
  if (with_sensitivity) flow.sensitivity = Eigen::Map<const Eigen::MatrixXd>(y.data() + n, n, n);
  return flow;
}

}  // namespace swimcont

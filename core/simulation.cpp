#include "core/simulation.hpp"

#include "core/collocation.hpp"  // winding_between, winding_offset

#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

namespace swimcont {

const char* to_string(SimulationStop stop) {
  switch (stop) {
    case SimulationStop::converged: return "converged";
    case SimulationStop::period_limit: return "period_limit";
    case SimulationStop::stopped_by_observer: return "stopped";
    case SimulationStop::interrupted: return "interrupted";
  }
  return "?";
}

TimeGridCheck check_time_grid(double period, double periods, double samples_per_period) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  // Steps are fractions of the sample spacing down to ~eps of it: keep them normal numbers.
  constexpr double min_spacing = 1e3 * std::numeric_limits<double>::min() / eps;
  constexpr double max_end_time = 1e300;
  auto text = [](double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  };
  // The bounds on omega that follow, for T = 2 pi / omega (Model::period).
  const double two_pi = 2.0 * std::numbers::pi;
  TimeGridCheck c;
  if (!(period > 0.0) || !std::isfinite(period)) {
    c.problem = TimeGridProblem::period_not_finite;
    c.reason = "the period T = 2 pi / omega = " + text(period) +
               " is not a finite positive number in double precision: use omega of at least " +
               text(two_pi * std::max(1.0, periods) / max_end_time);
  } else if (period / samples_per_period < min_spacing) {
    c.problem = TimeGridProblem::spacing_underflow;
    c.reason = "the period T = 2 pi / omega = " + text(period) + " split into " + text(samples_per_period) +
               " samples gives time steps below " + text(min_spacing) +
               ", too close to the smallest double to integrate: use omega of at most " +
               text(two_pi / (min_spacing * samples_per_period));
  } else if (!(periods * period <= max_end_time)) {
    c.problem = TimeGridProblem::end_time_overflow;
    c.reason = "the end time " + text(periods) + " periods x T = " + text(periods * period) + " exceeds " +
               text(max_end_time) + ": use fewer periods or omega of at least " + text(two_pi * periods / max_end_time);
  } else if (periods * samples_per_period > 1.0 / (1e3 * eps)) {
    c.problem = TimeGridProblem::unresolved;
    c.reason = text(periods) + " periods of " + text(samples_per_period) +
               " samples are more output times than double precision separates on one time axis "
               "(at most " + text(1.0 / (1e3 * eps)) + "): use fewer periods";
  }
  return c;
}

bool has_planar_body_velocity(const Model& model) {
  const int b = model.body_velocity_observable();
  return b >= 0 && b + 3 <= model.observable_count();
}

namespace {

// Layout of the integrated vector: the model state, the pose (x, y, theta) when the model has a
// body velocity, then quadrature states reset at each period start: integral of z, of theta
// (pose only) and of each observable.
struct AugmentedLayout {
  int n = 0, ng = 0;
  bool pose = false;
  int pose_at = 0, state_integral_at = 0, theta_integral_at = 0, observable_integral_at = 0, size = 0;

  AugmentedLayout(int n_, int ng_, bool pose_) : n(n_), ng(ng_), pose(pose_) {
    pose_at = n;
    state_integral_at = n + (pose ? 3 : 0);
    theta_integral_at = state_integral_at + n;
    observable_integral_at = theta_integral_at + (pose ? 1 : 0);
    size = observable_integral_at + ng;
  }
};

// Running minimum and maximum of each state over the samples of one period, refined by the
// vertex of the parabola through the extreme sample and its two neighbours. The samples of a
// period are equally spaced and include both ends; for a periodic solution they wrap around,
// so an extreme at an end is refined with the neighbours across the period boundary.
class ExtremaTracker {
 public:
  ExtremaTracker(int n, int samples) : values_(n, samples + 1) {}
  void set(int j, const Eigen::Ref<const Eigen::VectorXd>& z) { values_.col(j) = z; }

  Eigen::VectorXd amplitude() const {
    const int n = static_cast<int>(values_.rows());
    const int m = static_cast<int>(values_.cols()) - 1;  // intervals
    Eigen::VectorXd amp(n);
    for (int i = 0; i < n; ++i) {
      Eigen::Index jmax = 0, jmin = 0;
      values_.row(i).maxCoeff(&jmax);
      values_.row(i).minCoeff(&jmin);
      amp[i] = 0.5 * (refined(i, static_cast<int>(jmax), m) - refined(i, static_cast<int>(jmin), m));
    }
    return amp;
  }

 private:
  double refined(int i, int j, int m) const {
    const double b = values_(i, j);
    if (m < 2) return b;
    const int left = j == 0 ? m - 1 : j - 1;
    const int right = j == m ? 1 : j + 1;
    const double a = values_(i, left), c = values_(i, right);
    const double curvature = a - 2.0 * b + c;
    if (curvature == 0.0) return b;
    const double vertex = b - (c - a) * (c - a) / (8.0 * curvature);
    // The vertex lies within one sample spacing of the extreme sample only when the three
    // samples bracket it; otherwise (a transient) keep the sample value.
    const double offset = -(c - a) / (2.0 * curvature);
    return std::abs(offset) <= 1.0 ? vertex : b;
  }

  Eigen::MatrixXd values_;
};

}  // namespace

SimulationResult simulate(const Model& model, const Eigen::VectorXd& parameters, const Eigen::VectorXd& initial_state,
                          const SimulationOptions& options, const SimulationObserver& observer) {
  const int n = model.state_dimension();
  const int ng = model.observable_count();
  if (initial_state.size() != n)
    throw Error("simulate: the initial state has " + std::to_string(initial_state.size()) + " entries, model '" +
                model.name() + "' has " + std::to_string(n) + " states");
  if (parameters.size() != model.parameter_count())
    throw Error("simulate: expected " + std::to_string(model.parameter_count()) + " parameters, got " +
                std::to_string(parameters.size()));
  if (options.samples_per_period < 1 || options.max_periods < 1)
    throw Error("simulate: samples_per_period and max_periods must be at least 1");
  const double omega = parameters[model.frequency_parameter()];
  if (!(omega > 0.0) || !std::isfinite(omega))
    throw Error("simulate: the forcing frequency must be positive and finite, got " + std::to_string(omega));

  const bool pose = has_planar_body_velocity(model);
  const int b = model.body_velocity_observable();
  const AugmentedLayout layout(n, ng, pose);
  const double T = model.period(parameters);

  // Trajectory samples are every `stride`-th statistics sample.
  const int stride = std::max(1, (options.statistics_samples_per_period + options.samples_per_period - 1) /
                                     options.samples_per_period);
  const int samples = stride * options.samples_per_period;
  if (const TimeGridCheck grid = check_time_grid(T, static_cast<double>(options.max_periods), samples); !grid.ok())
    throw Error("simulate: " + grid.reason);

  Eigen::VectorXd g(std::max(ng, 1));
  OdeSystem system = [&](double t, const double* y, double* dy) {
    model.rhs(t, y, parameters.data(), dy);
    if (ng > 0) model.observables(t, y, parameters.data(), g.data());
    if (pose) {
      const double theta = y[layout.pose_at + 2];
      const double c = std::cos(theta), s = std::sin(theta);
      const double vx = g[b], vy = g[b + 1], rate = g[b + 2];
      dy[layout.pose_at] = c * vx - s * vy;  // q' = Rot(theta) v  (paper eq. 3)
      dy[layout.pose_at + 1] = s * vx + c * vy;
      dy[layout.pose_at + 2] = rate;
      dy[layout.theta_integral_at] = theta;
    }
    for (int i = 0; i < n; ++i) dy[layout.state_integral_at + i] = y[i];
    for (int i = 0; i < ng; ++i) dy[layout.observable_integral_at + i] = g[i];
  };

  Eigen::VectorXd y = Eigen::VectorXd::Zero(layout.size);
  y.head(n) = initial_state;
  // The pose angle starts from the orientation state when the model declares one (as
  // measure_orbit does, core/orbit_observables.cpp), so both report the same theta_bar.
  if (pose && model.orientation_state() >= 0) y[layout.pose_at + 2] = initial_state[model.orientation_state()];
  auto pose_of = [&](const Eigen::VectorXd& v) -> Eigen::Vector3d {
    return pose ? Eigen::Vector3d(v.segment<3>(layout.pose_at)) : Eigen::Vector3d::Zero();
  };

  SimulationResult result;
  result.period = T;
  if (observer.on_sample) observer.on_sample(0.0, initial_state, pose_of(y));

  std::vector<double> times(samples + 1);
  ExtremaTracker extrema(n, samples);
  for (long k = 1; k <= options.max_periods; ++k) {
    // Period k covers [(k-1) T, k T]; times are computed from k, so they do not drift.
    const double t0 = static_cast<double>(k - 1) * T;
    for (int j = 0; j <= samples; ++j) times[j] = t0 + T * static_cast<double>(j) / samples;
    times[samples] = static_cast<double>(k) * T;

    PeriodRecord rec;
    rec.index = k;
    rec.t_start = t0;
    rec.t_end = times[samples];
    rec.state_start = y.head(n);
    rec.pose_start = pose_of(y);
    y.segment(layout.state_integral_at, layout.size - layout.state_integral_at).setZero();

    int j = 0;
    OdeObserver sample = [&](double t, const Eigen::VectorXd& s) {
      extrema.set(j, s.head(n));
      if (j > 0 && j % stride == 0 && observer.on_sample) observer.on_sample(t, s.head(n), pose_of(s));
      ++j;
    };
    if (integrate(system, y, times, sample, options.integrator) == IntegrationOutcome::interrupted) {
      result.stop = SimulationStop::interrupted;  // the partial period is not a record
      break;
    }
    if (j != samples + 1)
      throw NumericalError("simulate: the integrator delivered " + std::to_string(j) + " of " +
                           std::to_string(samples + 1) + " samples in period " + std::to_string(k));

    rec.state_end = y.head(n);
    rec.winding = winding_between(model, rec.state_start, rec.state_end);
    rec.map_change = (rec.state_end - rec.state_start - winding_offset(model, rec.winding)).cwiseAbs().maxCoeff();
    rec.state_mean = y.segment(layout.state_integral_at, n) / T;
    rec.state_amplitude = extrema.amplitude();
    rec.observable_mean = y.segment(layout.observable_integral_at, ng) / T;
    rec.pose_end = pose_of(y);
    if (pose) {
      // Paper section 4: theta_bar, d = Delta r . (cos theta_bar, sin theta_bar), V_bar = d / T.
      rec.has_locomotion = true;
      rec.theta_bar = y[layout.theta_integral_at] / T;
      const Eigen::Vector2d dr = rec.pose_end.head<2>() - rec.pose_start.head<2>();
      rec.d = dr.x() * std::cos(rec.theta_bar) + dr.y() * std::sin(rec.theta_bar);
      rec.V_bar = rec.d / T;
      rec.delta_theta = rec.pose_end.z() - rec.pose_start.z();
      rec.kappa = rec.d != 0.0 ? rec.delta_theta / rec.d : std::numeric_limits<double>::quiet_NaN();
    }

    if (!options.keep_all_periods) result.periods.clear();
    result.periods.push_back(rec);
    result.converged = rec.map_change < options.convergence_tolerance;
    const bool go_on = observer.on_period ? observer.on_period(result.periods.back()) : true;
    if (options.until_converged && result.converged) {
      result.stop = SimulationStop::converged;
      break;
    }
    if (!go_on) {
      result.stop = SimulationStop::stopped_by_observer;
      break;
    }
  }
  result.final_state = y.head(n);
  result.final_pose = pose_of(y);
  return result;
}

std::span<const FieldRule<SimulationOptions>> SimulationOptions::field_rules() {
  using S = SimulationOptions;
  static const FieldRule<S> rules[] = {
      {"max_periods", &S::max_periods, at_least(1).at_most(1e9)},
      {"convergence_tolerance", &S::convergence_tolerance, greater_than(0)},
      {"samples_per_period", &S::samples_per_period, at_least(1).at_most(100000)},
      {"statistics_samples_per_period", &S::statistics_samples_per_period, at_least(1)},
  };
  return rules;
}

std::vector<SettingsViolation> SimulationOptions::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  check_field_rules(integrator, out, "integrator.");
  return out;
}

}  // namespace swimcont

#include "continuation/pitchfork_curve.hpp"

#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/sparse_linear_solver.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace swimcont {

namespace {

// Scaled coordinates of the parameter plane: log of a log-scale parameter, else the parameter
// over its range's width (1 when the range is not finite), so that both axes count alike.
struct PlaneScale {
  bool log = false;
  double width = 1.0;
  double to(double p) const { return log ? std::log(p) : p / width; }
  double from(double x) const { return log ? std::exp(x) : x * width; }
};

PlaneScale scale_of(bool log, double lower, double upper) {
  PlaneScale s;
  s.log = log;
  if (!log && std::isfinite(lower) && std::isfinite(upper) && upper > lower) s.width = upper - lower;
  return s;
}

// The symmetric orbit and g = det(I + DP) at one point of the plane.
struct Evaluation {
  Eigen::VectorXd u;
  double g = 0.0;
};

class PitchforkTest {
 public:
  PitchforkTest(Eigen::VectorXd base, int first, int second, PlaneScale s1, PlaneScale s2, std::string solver)
      : base_(std::move(base)), first_(first), second_(second), s1_(s1), s2_(s2), solver_(std::move(solver)) {}

  Eigen::VectorXd parameters(const Eigen::Vector2d& x) const {
    Eigen::VectorXd p = base_;
    p[first_] = s1_.from(x[0]);
    p[second_] = s2_.from(x[1]);
    return p;
  }
  Eigen::Vector2d coordinates(const Eigen::VectorXd& p) const { return {s1_.to(p[first_]), s2_.to(p[second_])}; }

  // Newton from the guess u, then the half map's Jacobian; false when Newton fails.
  bool evaluate(const CollocationSystem& system, const Eigen::Vector2d& x, const Eigen::VectorXd& guess,
                Evaluation& out) const {
    const Eigen::VectorXd p = parameters(x);
    out.u = guess;
    NewtonOptions options;
    options.tolerance = 1e-11;
    options.max_iterations = 12;
    options.linear_solver = solver_;
    try {
      if (!solve_collocation(system, p, out.u, options).converged) return false;
      const Eigen::MatrixXd dp = system.period_map_jacobian(out.u, p);
      out.g = (Eigen::MatrixXd::Identity(dp.rows(), dp.cols()) + dp).determinant();
    } catch (const Error&) {
      return false;  // a model that cannot be evaluated there, or a singular Jacobian
    }
    return std::isfinite(out.g);
  }

 private:
  Eigen::VectorXd base_;
  int first_, second_;
  PlaneScale s1_, s2_;
  std::string solver_;
};

// The turning points in the second coordinate: at each interior point whose neighbours both lie
// on the same side of it in x[1], the extremum of the parabola through the three, parametrised
// by the chord lengths.
void find_turning_points(PitchforkCurve& curve, const PitchforkTest& test) {
  auto x_of = [&](size_t i) { return test.coordinates(curve.points[i].p); };
  for (size_t i = 1; i + 1 < curve.points.size(); ++i) {
    const Eigen::Vector2d a = x_of(i - 1), b = x_of(i), c = x_of(i + 1);
    if ((b[1] - a[1]) * (c[1] - b[1]) >= 0) continue;
    const double t0 = -(b - a).norm(), t2 = (c - b).norm();  // chord parameter, b at 0
    // Through (t0, a), (0, b), (t2, c): q(t) = b + alpha t + beta t^2, per coordinate.
    const Eigen::Vector2d beta = ((c - b) / t2 - (a - b) / t0) / (t2 - t0);
    const Eigen::Vector2d alpha = (c - b) / t2 - beta * t2;
    if (beta[1] == 0.0) continue;
    const double t = -alpha[1] / (2 * beta[1]);
    curve.turning_points.push_back(test.parameters(b + alpha * t + beta * t * t));
  }
}

void end_curve(PitchforkCurve& curve, StopReason stop, const char* message) {
  curve.stop = stop;
  curve.stop_message = message;
}

// The tracing itself (follow_pitchfork): fills curve.points and curve.stop.
template <class Inside>
void trace_curve(const Model& model, const SpecialPoint& pitchfork, const PitchforkCurveSettings& settings,
                 int direction, const PitchforkTest& test, const Inside& inside, PitchforkCurve& curve) {
  std::shared_ptr<const CollocationSystem> system = pitchfork.point.system;
  const Eigen::VectorXd& p0 = pitchfork.point.p;
  Eigen::Vector2d x = test.coordinates(p0);
  Evaluation here;
  if (!test.evaluate(*system, x, pitchfork.point.u, here)) {
    end_curve(curve, StopReason::start_not_converged, "the symmetric orbit at the pitchfork did not converge");
    return;
  }
  curve.points.push_back({test.parameters(x), system, here.u, here.g});

  // The first tangent: normal to grad g (forward differences in the scaled plane).
  Eigen::Vector2d tangent;
  {
    const double h = 1e-6;
    Evaluation e1, e2;
    if (!test.evaluate(*system, x + Eigen::Vector2d(h, 0), here.u, e1) ||
        !test.evaluate(*system, x + Eigen::Vector2d(0, h), here.u, e2)) {
      end_curve(curve, StopReason::singular_start, "the test function's gradient could not be evaluated at the pitchfork");
      return;
    }
    const Eigen::Vector2d gradient((e1.g - here.g) / h, (e2.g - here.g) / h);
    if (!(gradient.norm() > 0)) {
      end_curve(curve, StopReason::singular_start, "the pitchfork is degenerate (the test function's gradient vanishes)");
      return;
    }
    tangent = Eigen::Vector2d(-gradient[1], gradient[0]).normalized();
    const double along = tangent[1] != 0.0 ? tangent[1] : tangent[0];
    if ((along > 0) != (direction > 0)) tangent = -tangent;
  }

  double ds = settings.ds;
  const Eigen::Vector2d start = x;
  for (int n = 1; n < settings.max_points; ++n) {
    if (settings.interrupt && settings.interrupt->load()) {
      end_curve(curve, StopReason::interrupted, "interrupted");
      return;
    }
    bool accepted = false;
    Eigen::Vector2d next;
    Evaluation at;
    while (!accepted) {
      // Corrector: the secant method for g along the line through the prediction, normal to
      // the tangent, from the last point's orbit.
      const Eigen::Vector2d predicted = x + ds * tangent, normal(-tangent[1], tangent[0]);
      double s_a = 0.0, s_b = 1e-3 * ds;
      Evaluation e_a, e_b;
      bool ok = test.evaluate(*system, predicted, here.u, e_a) &&
                test.evaluate(*system, predicted + s_b * normal, e_a.u, e_b);
      for (int it = 0; ok && it < 20; ++it) {
        if (e_b.g == e_a.g) {
          ok = false;
          break;
        }
        const double s_c = s_b - e_b.g * (s_b - s_a) / (e_b.g - e_a.g);
        if (!std::isfinite(s_c) || std::abs(s_c) > ds) {
          ok = false;  // the line misses the curve near the prediction
          break;
        }
        Evaluation e_c;
        if (!test.evaluate(*system, predicted + s_c * normal, e_b.u, e_c)) {
          ok = false;
          break;
        }
        s_a = s_b;
        e_a = std::move(e_b);
        s_b = s_c;
        e_b = std::move(e_c);
        if (std::abs(s_b - s_a) < settings.tolerance) break;
        if (it == 19) ok = false;
      }
      if (ok) {
        next = predicted + s_b * normal;
        const Eigen::Vector2d secant = (next - x).normalized();
        ok = secant.dot(tangent) > 0.8;  // no sharp turn: the corrector stayed on this curve
        if (ok) {
          at = std::move(e_b);
          tangent = secant;
          accepted = true;
          if (ds < settings.ds_max) ds = std::min(1.3 * ds, settings.ds_max);
          break;
        }
      }
      ds *= 0.5;
      if (ds < settings.ds_min) {
        end_curve(curve, StopReason::step_below_minimum, "the corrector failed even with the minimum step");
        return;
      }
    }
    x = next;
    here = std::move(at);
    const Eigen::VectorXd p = test.parameters(x);
    if (!inside(p)) {
      end_curve(curve, StopReason::range_end, "left the parameter range");
      return;
    }
    curve.points.push_back({p, system, here.u, here.g});
    if (n >= 3 && (x - start).norm() < 0.5 * ds) {
      end_curve(curve, StopReason::closed_curve, "the curve closed on its start");
      return;
    }
    // The orbit changes along the curve: keep its mesh equidistributed (same NTST).
    if (settings.adapt_mesh_every > 0 && n % settings.adapt_mesh_every == 0) {
      auto adapted = std::make_shared<CollocationSystem>(model, adapt_mesh(*system, here.u, system->mesh().ntst()),
                                                         OrbitSymmetry::half_period);
      Evaluation moved;
      if (test.evaluate(*adapted, x, system->transfer(here.u, *adapted), moved)) {
        system = adapted;
        here = std::move(moved);
        curve.points.back().system = system;
        curve.points.back().u = here.u;
        curve.points.back().test = here.g;
      }
    }
  }
  end_curve(curve, StopReason::max_points, "reached the maximum number of points");
}

}  // namespace

std::span<const FieldRule<PitchforkCurveSettings>> PitchforkCurveSettings::field_rules() {
  using S = PitchforkCurveSettings;
  static const FieldRule<S> rules[] = {
      {"ds", &S::ds, greater_than(0)},
      {"ds_min", &S::ds_min, greater_than(0)},
      {"ds_max", &S::ds_max, greater_than(0)},
      {"max_points", &S::max_points, at_least(2)},
      {"tolerance", &S::tolerance, greater_than(0)},
      {"adapt_mesh_every", &S::adapt_mesh_every, at_least(0), "0: never"},
  };
  return rules;
}

std::vector<SettingsViolation> PitchforkCurveSettings::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  if (second.empty()) out.push_back({"second", "names no parameter"});
  if (!(ds_min <= ds && ds <= ds_max)) out.push_back({"ds", "must satisfy ds_min <= ds <= ds_max"});
  if (!(second_lower < second_upper))
    out.push_back({"second_lower", "the range is empty: second_lower must be below second_upper"});
  if (second_log && !(second_lower > 0)) out.push_back({"second_lower", "a log scale needs a positive range"});
  if (std::string problem = linear_solver_name_problem(linear_solver); !problem.empty())
    out.push_back({"linear_solver", std::move(problem)});
  return out;
}

PitchforkCurve follow_pitchfork(const Model& model, const SpecialPoint& pitchfork, const PitchforkCurveSettings& settings,
                                int direction) {
  if (pitchfork.type != SpecialPointType::pitchfork || !pitchfork.point.system ||
      pitchfork.point.system->symmetry() != OrbitSymmetry::half_period)
    throw Error("following a pitchfork needs one located on a symmetric (half-period) branch");
  if (auto violations = settings.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  const int first = model.parameter_index(settings.first), second = model.parameter_index(settings.second);
  if (first == second) throw Error("following a pitchfork needs two different parameters");
  const PlaneScale s1 = scale_of(settings.first_log, settings.first_lower, settings.first_upper);
  const PlaneScale s2 = scale_of(settings.second_log, settings.second_lower, settings.second_upper);
  const Eigen::VectorXd& p0 = pitchfork.point.p;
  if ((s1.log && !(p0[first] > 0)) || (s2.log && !(p0[second] > 0)))
    throw Error("a log-scale parameter of the pitchfork curve must be positive");
  const PitchforkTest test(p0, first, second, s1, s2, settings.linear_solver);
  auto inside = [&](const Eigen::VectorXd& p) {
    return p[first] >= settings.first_lower && p[first] <= settings.first_upper && p[second] >= settings.second_lower &&
           p[second] <= settings.second_upper;
  };

  PitchforkCurve curve;
  trace_curve(model, pitchfork, settings, direction, test, inside, curve);
  find_turning_points(curve, test);
  return curve;
}

}  // namespace swimcont

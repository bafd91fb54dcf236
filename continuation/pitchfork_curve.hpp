// Following a symmetry-breaking pitchfork in two parameters (the paper's Fig. 9: the stability
// limit of the symmetric orbit in the k_1-omega plane).
//
// On a symmetric branch, computed on half a period, a pitchfork is a regular zero of
// g(p) = det(I + DP(p)), DP the Jacobian of the half-period map (docs/theory.md section 5). In the plane of
// two parameters the pitchforks form the curve g = 0, traced by pseudo-arclength in scaled
// coordinates (log of a parameter on a log scale, else the parameter over its range width):
// a predictor along the secant of the last two points, then a corrector on the line through
// the prediction normal to it, where g is solved for by the secant method, the symmetric orbit
// re-solved by Newton at each trial. The curve may turn in either parameter (its tip, where two
// pitchforks of a one-parameter run meet, is a regular point of it).
//
//   PitchforkCurveSettings s;  s.second = "k_1";  s.second_lower = 0; ...
//   PitchforkCurve curve = follow_pitchfork(model, pitchfork, s, +1);
#pragma once

#include "continuation/branch.hpp"
#include "core/settings_rules.hpp"

#include <atomic>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swimcont {

struct PitchforkCurveSettings {
  std::string first = "omega";  // the pitchfork's own parameter (its one-parameter branch's)
  std::string second = "k_1";   // the second parameter
  double first_lower = -std::numeric_limits<double>::infinity(), first_upper = std::numeric_limits<double>::infinity();
  double second_lower = -std::numeric_limits<double>::infinity(), second_upper = std::numeric_limits<double>::infinity();
  bool first_log = false, second_log = false;  // arclength in log(parameter) (parameter > 0)
  // Arclength in the scaled plane.
  double ds = 0.02;
  double ds_min = 1e-5;
  double ds_max = 0.05;
  int max_points = 400;
  double tolerance = 1e-10;  // on the corrector's position along its line (scaled units)
  int adapt_mesh_every = 5;  // points between mesh redistributions (same NTST); 0: never
  std::string linear_solver = "condensation";
  // Set by a signal handler: the curve stops after the current point.
  const std::atomic<bool>* interrupt = nullptr;

  static std::span<const FieldRule<PitchforkCurveSettings>> field_rules();
  // The field rules, 0 < ds_min <= ds <= ds_max, a nonempty range of the second parameter
  // (positive on a log scale) and a second parameter named.
  std::vector<SettingsViolation> validate() const;
};

struct PitchforkCurvePoint {
  Eigen::VectorXd p;  // every parameter
  std::shared_ptr<const CollocationSystem> system;  // half-period discretisation of the orbit
  Eigen::VectorXd u;  // the symmetric orbit at the pitchfork
  double test = 0.0;  // det(I + DP) there (zero to the tolerance)
};

struct PitchforkCurve {
  std::vector<PitchforkCurvePoint> points;  // from the start pitchfork on
  // Where the curve turns in the second parameter (a local extremum of it along the curve: the
  // tip, where the two pitchforks of a one-parameter run meet), every parameter, estimated by
  // the parabola through the three points around it in the scaled plane.
  std::vector<Eigen::VectorXd> turning_points;
  // Why the curve ends: range_end (it left the parameter range), closed_curve, max_points,
  // step_below_minimum, start_not_converged, singular_start (no tangent at the pitchfork),
  // interrupted; the message in words (the files' stop_reason).
  StopReason stop = StopReason::none;
  std::string stop_message;
};

// Follows `pitchfork` (located on a symmetric, half-period branch) in its own parameter
// settings.first and settings.second, leaving the start with settings.second increasing
// (direction +1) or decreasing (-1).
PitchforkCurve follow_pitchfork(const Model& model, const SpecialPoint& pitchfork, const PitchforkCurveSettings& settings,
                                int direction);

}  // namespace swimcont

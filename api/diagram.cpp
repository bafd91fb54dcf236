// continue_diagram: one run of the continuation in one parameter, its branch switching and its
// pitchfork curves (include/swimcont/swimcont.hpp).
#include <swimcont/swimcont.hpp>

#include <algorithm>

namespace swimcont {

namespace {

bool interrupted(const ContinuationSettings& s) { return s.interrupt && s.interrupt->load(); }

// The pitchforks of the symmetric branches in branch order, then along each branch: where
// branch switching starts and the pitchfork curves are followed from.
std::vector<const SpecialPoint*> symmetric_pitchforks(const std::vector<Branch>& branches) {
  std::vector<const SpecialPoint*> out;
  for (const Branch& b : branches) {
    if (b.symmetry != OrbitSymmetry::half_period) continue;
    for (const SpecialPoint& sp : b.special_points)
      if (sp.type == SpecialPointType::pitchfork) out.push_back(&sp);
  }
  std::stable_sort(out.begin(), out.end(), [](const SpecialPoint* a, const SpecialPoint* b) {
    return a->branch != b->branch ? a->branch < b->branch : a->label < b->label;
  });
  return out;
}

// A point of the (first, second) plane lies on a curve already traced: within 1 % of the chord
// between two of its points (their spacing puts the chord that far from the curve; two different
// curves that close are not to be expected).
bool on_a_curve(const std::vector<FollowedCurve>& curves, const Eigen::VectorXd& p, int first, int second) {
  for (const auto& c : curves)
    for (size_t i = 1; i < c.curve.points.size(); ++i) {
      const auto &a = c.curve.points[i - 1].p, &b = c.curve.points[i].p;
      if ((a[second] - p[second]) * (b[second] - p[second]) > 0) continue;
      const double t = a[second] == b[second] ? 0.0 : (p[second] - a[second]) / (b[second] - a[second]);
      if (std::abs(a[first] + t * (b[first] - a[first]) - p[first]) < 1e-2 * std::abs(p[first])) return true;
    }
  return false;
}

}  // namespace

std::vector<FollowedCurve> follow_pitchforks(const Model& model, const std::vector<SpecialPoint>& pitchforks,
                                             const PitchforkCurveSettings& settings,
                                             const PitchforkCurvesObserver& observer) {
  const int first = model.parameter_index(settings.first), second = model.parameter_index(settings.second);
  std::vector<FollowedCurve> curves;
  for (const SpecialPoint& sp : pitchforks) {
    if (on_a_curve(curves, sp.point.p, first, second)) continue;
    for (int direction : {+1, -1}) {
      if (settings.interrupt && settings.interrupt->load()) return curves;
      if (observer.starting) observer.starting(sp, direction);
      curves.push_back({sp.label, direction, follow_pitchfork(model, sp, settings, direction)});
      if (observer.finished) observer.finished(curves.back());
    }
  }
  return curves;
}

ContinuationSettings continuation_defaults(const Model& model) {
  ContinuationSettings s;
  if (has_planar_body_velocity(model)) {
    s.zero_observables = {"d", "delta_theta"};
    s.extremum_observables = {"d", "V_bar"};
  }
  return s;
}

std::vector<SettingsViolation> DiagramSettings::validate() const {
  std::vector<SettingsViolation> out;
  for (SettingsViolation v : continuation.validate()) {
    v.field = "continuation." + v.field;
    out.push_back(std::move(v));
  }
  if (!trace_up && !trace_down) out.push_back({"trace_up", "and trace_down are both off: nothing to trace"});
  if (follow) {
    if (follow->second.empty()) out.push_back({"follow.second", "names no parameter"});
    if (follow->second == continuation.parameter)
      out.push_back({"follow.second", "is the continuation parameter itself: name a second one"});
    if (!(follow->second_lower < follow->second_upper))
      out.push_back({"follow.second_lower", "the range is empty: second_lower must be below second_upper"});
    if (follow->second_log && !(follow->second_lower > 0))
      out.push_back({"follow.second_lower", "a log scale needs a positive range"});
    if (!(follow->ds_min > 0 && follow->ds_min <= follow->ds && follow->ds <= follow->ds_max))
      out.push_back({"follow.ds", "must satisfy 0 < ds_min <= ds <= ds_max"});
    if (follow->max_points < 1) out.push_back({"follow.max_points", "must be at least 1"});
  }
  return out;
}

std::vector<const SpecialPoint*> Diagram::special_points(std::optional<SpecialPointType> type) const {
  std::vector<const SpecialPoint*> out;
  for (const Branch& b : branches)
    for (const SpecialPoint& sp : b.special_points)
      if (!type || sp.type == *type) out.push_back(&sp);
  return out;
}

const BranchPoint* Diagram::labelled(int label) const {
  for (const Branch& b : branches)
    for (const BranchPoint& p : b.points)
      if (p.label == label) return &p;
  return nullptr;
}

bool Diagram::complete() const {
  return std::all_of(branches.begin(), branches.end(), [](const Branch& b) { return is_regular_end(b.stop); });
}

Diagram continue_diagram(const Model& model, const Orbit& start, const DiagramSettings& settings,
                         const DiagramObserver& observer) {
  if (auto violations = settings.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  const ContinuationSettings& c = settings.continuation;
  ContinuationRun run(model, start.parameters, c, observer.on_step);
  if (settings.trace_up) run.trace(start.system, start.u, +1);
  if (settings.trace_down && !interrupted(c)) run.trace(start.system, start.u, -1);
  if (settings.switch_at_pitchforks) {
    // Copies: switching appends to the branches the pointers point into.
    std::vector<SpecialPoint> pitchforks;
    for (const SpecialPoint* sp : symmetric_pitchforks(run.branches())) pitchforks.push_back(*sp);
    for (const SpecialPoint& sp : pitchforks) {
      if (interrupted(c)) break;
      run.switch_at(sp);
    }
  }
  Diagram out;
  out.parameter = c.parameter;
  out.branches = std::move(run.branches());
  if (settings.follow && !interrupted(c)) {
    PitchforkCurveSettings f = *settings.follow;
    f.first = c.parameter;
    f.first_lower = c.lower;
    f.first_upper = c.upper;
    f.first_log = c.log_scale;
    if (!f.interrupt) f.interrupt = c.interrupt;
    std::vector<SpecialPoint> pitchforks;
    for (const SpecialPoint* sp : symmetric_pitchforks(out.branches)) pitchforks.push_back(*sp);
    out.curves = follow_pitchforks(model, pitchforks, f);
  }
  return out;
}

GaitOptimum optimise(const Orbit& start, const GaitOptimisationProblem& problem, const GaitOptimisationOptions& options,
                     const OptimisationCallback& callback) {
  return optimise_gait(start.system, start.u, start.parameters, problem, options, callback);
}

}  // namespace swimcont

// continue_diagram: one run of the continuation in one parameter, its branch switching and its
// pitchfork curves (include/swimcont/swimcont.hpp).
#include <swimcont/diagram_run.hpp>
#include <swimcont/swimcont.hpp>

#include <algorithm>

namespace swimcont {

namespace {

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

std::vector<StoredBranch> MemoryDiagramStore::branches() const {
  const int free = model_.parameter_index(parameter_);
  std::vector<StoredBranch> out;
  for (size_t i = 0; i < branches_.size(); ++i) {
    const Branch& b = branches_[i];
    StoredBranch s{b.id, origins_[i], b.parent, b.parent_label, b.symmetry, b.stop, b.stop_message, {}, {}};
    for (const BranchPoint& p : b.points) s.points.push_back({p.p[free], p.label, p.label_type});
    for (const SpecialPoint& sp : b.special_points)
      if (sp.type == SpecialPointType::pitchfork) s.pitchforks.push_back({sp.label, sp.stable_before, sp.stable_after, sp.criticality});
    out.push_back(std::move(s));
  }
  return out;
}

Orbit MemoryDiagramStore::labelled_orbit(int label) const {
  for (const Branch& b : branches_)
    for (const BranchPoint& p : b.points)
      if (p.label == label) return {p.system, p.u, p.p};
  throw Error("the diagram has no point labelled " + std::to_string(label));
}

int MemoryDiagramStore::add(Branch& b, int target, BranchOrigin origin, int label_offset) {
  Branch* to = target > 0 ? &branches_.at(static_cast<size_t>(target - 1)) : nullptr;
  const size_t first = to && !b.points.empty() ? 1 : 0;  // a continued branch's first point is its last
  if (!to) {
    Branch& fresh = branches_.emplace_back();
    fresh.id = static_cast<int>(branches_.size());
    fresh.parent = b.parent;
    fresh.parent_label = b.parent_label;
    fresh.symmetry = b.symmetry;
    fresh.parameter = b.parameter;
    origins_.push_back(origin);
    to = &fresh;
  } else if (!to->points.empty() && to->points.back().label_type == "end") {
    to->points.back().label_type = "resumed";  // no longer the end: the branch goes on from here
  }
  const int index_offset = static_cast<int>(to->points.size()) - static_cast<int>(first);
  next_label_ = renumber_job_branch(b, first, label_offset, to->id, index_offset, next_label_);
  to->points.insert(to->points.end(), std::make_move_iterator(b.points.begin() + static_cast<std::ptrdiff_t>(first)),
                    std::make_move_iterator(b.points.end()));
  for (SpecialPoint& sp : b.special_points) to->special_points.push_back(std::move(sp));
  to->stop = b.stop;
  to->stop_message = b.stop_message;
  return to->id;
}

void MemoryDiagramStore::set_stop(int id, StopReason stop, const std::string& message) {
  Branch& b = branches_.at(static_cast<size_t>(id - 1));
  b.stop = stop;
  b.stop_message = message;
}

void MemoryDiagramStore::set_criticality(int label, const std::string& criticality) {
  for (Branch& b : branches_)
    for (SpecialPoint& sp : b.special_points)
      if (sp.label == label && sp.type == SpecialPointType::pitchfork) sp.criticality = criticality;
}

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
    for (SettingsViolation v : follow->validate()) {
      v.field = "follow." + v.field;
      out.push_back(std::move(v));
    }
    if (!follow->second.empty() && follow->second == continuation.parameter)
      out.push_back({"follow.second", "is the continuation parameter itself: name a second one"});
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
  MemoryDiagramStore store(model, settings.continuation.parameter);
  DiagramRunObserver relay;
  relay.on_step = observer.on_step;
  std::vector<FollowedCurve> curves = run_diagram(model, start.parameters, settings, store, [&] { return start; }, relay);
  Diagram out = store.diagram();
  out.curves = std::move(curves);
  return out;
}

GaitOptimum optimise(const Orbit& start, const GaitOptimisationProblem& problem, const GaitOptimisationOptions& options,
                     const OptimisationCallback& callback) {
  return optimise_gait(start.system, start.u, start.parameters, problem, options, callback);
}

}  // namespace swimcont

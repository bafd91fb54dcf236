// run_diagram: the jobs of a diagram run over a DiagramStore (include/swimcont/diagram_run.hpp).
// Each job is a ContinuationRun of its own, its branch ids and labels mapped to the store's.
#include <swimcont/diagram_run.hpp>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <tuple>

namespace swimcont {

const char* to_string(BranchOrigin origin) {
  switch (origin) {
    case BranchOrigin::up: return "up";
    case BranchOrigin::down: return "down";
    case BranchOrigin::switch_plus: return "switch+";
    case BranchOrigin::switch_minus: return "switch-";
  }
  return "up";
}

std::optional<BranchOrigin> parse_branch_origin(std::string_view text) {
  for (BranchOrigin o : {BranchOrigin::up, BranchOrigin::down, BranchOrigin::switch_plus, BranchOrigin::switch_minus})
    if (text == to_string(o)) return o;
  return std::nullopt;
}

int renumber_job_branch(Branch& b, size_t first, int label_offset, int id, int index_offset, int next_label) {
  for (size_t i = first; i < b.points.size(); ++i) {
    BranchPoint& pt = b.points[i];
    if (pt.label <= 0) continue;
    pt.label += label_offset;
    next_label = std::max(next_label, pt.label + 1);
  }
  for (SpecialPoint& sp : b.special_points) {
    sp.label += label_offset;
    sp.point.label = sp.label;
    sp.branch = id;
    sp.index += index_offset;
  }
  return next_label;
}

namespace {

bool is_switch(BranchOrigin o) { return o == BranchOrigin::switch_plus || o == BranchOrigin::switch_minus; }

int index_of_label(const StoredBranch& b, int label) {
  for (size_t i = 0; i < b.points.size(); ++i)
    if (b.points[i].label == label) return static_cast<int>(i);
  return 0;
}

// The pitchforks of the symmetric branches, in branch order, then along each branch: where
// branch switching starts, asymmetric branches end and pitchfork curves are followed from.
std::vector<int> symmetric_pitchforks(const std::vector<StoredBranch>& branches) {
  std::vector<std::pair<int, int>> found;  // (branch, label)
  for (const StoredBranch& b : branches)
    if (b.symmetry == OrbitSymmetry::half_period)
      for (const StoredPitchfork& p : b.pitchforks) found.emplace_back(b.id, p.label);
  std::sort(found.begin(), found.end());
  std::vector<int> labels;
  for (const auto& f : found) labels.push_back(f.second);
  return labels;
}

// A pitchfork as ContinuationRun::switch_at and add_known_pitchfork take it.
SpecialPoint pitchfork_point(int label, const Orbit& at) {
  SpecialPoint sp;
  sp.label = label;
  sp.type = SpecialPointType::pitchfork;
  sp.point.system = at.system;
  sp.point.u = at.u;
  sp.point.p = at.parameters;
  return sp;
}

class DiagramJobs {
 public:
  DiagramJobs(const Model& model, const Eigen::VectorXd& parameters, const DiagramSettings& settings,
              DiagramStore& store, const DiagramRunObserver& observer)
      : model_(model), parameters_(parameters), settings_(settings), store_(store), observer_(observer),
        free_(model.parameter_index(settings.continuation.parameter)) {}

  bool interrupted() const { return settings_.continuation.interrupt && settings_.continuation.interrupt->load(); }

  void run_all(const std::function<Orbit()>& start) {
    const std::vector<StoredBranch> stored = store_.branches();
    std::map<int, std::map<int, int>> redo_switches;  // pitchfork label -> (sign -> branch id)
    for (const StoredBranch& b : stored) {
      if (interrupted()) break;
      if (b.stop != StopReason::interrupted) continue;
      if (is_switch(b.origin) && b.points.size() <= 1)
        redo_switches[b.parent_label][b.origin == BranchOrigin::switch_plus ? +1 : -1] = b.id;  // only its start: switch again
      else
        continue_branch(b.id);
    }
    for (const auto& [label, targets] : redo_switches) {
      if (interrupted()) break;
      switch_at(label, targets);
    }
    std::optional<Orbit> start_orbit;
    for (const auto& [wanted, origin, direction] : {std::tuple{settings_.trace_up, BranchOrigin::up, +1},
                                                     std::tuple{settings_.trace_down, BranchOrigin::down, -1}}) {
      if (!wanted || with_origin(store_.branches(), origin) || interrupted()) continue;
      if (!start_orbit) start_orbit = start_from_store(start);
      trace_from_start(*start_orbit, direction, origin);
    }
    if (!settings_.switch_at_pitchforks) return;
    for (int label : symmetric_pitchforks(store_.branches())) {
      if (interrupted()) break;
      const std::vector<int> switched = store_.switched();
      if (std::count(switched.begin(), switched.end(), label) || has_children(store_.branches(), label)) continue;
      switch_at(label, {});
    }
  }

  // The pitchfork curves from the pitchforks of the symmetric branches (follow_pitchforks: a
  // pitchfork on a curve already traced is skipped); first and its range are the continuation's.
  std::vector<FollowedCurve> follow() {
    if (!settings_.follow || interrupted()) return {};
    PitchforkCurveSettings f = *settings_.follow;
    const ContinuationSettings& c = settings_.continuation;
    f.first = c.parameter;
    f.first_lower = c.lower;
    f.first_upper = c.upper;
    f.first_log = c.log_scale;
    if (!f.interrupt) f.interrupt = c.interrupt;
    std::vector<SpecialPoint> pitchforks;
    for (int label : symmetric_pitchforks(store_.branches()))
      pitchforks.push_back(pitchfork_point(label, store_.labelled_orbit(label)));
    return follow_pitchforks(model_, pitchforks, f, observer_.curves);
  }

 private:
  static const StoredBranch* with_origin(const std::vector<StoredBranch>& branches, BranchOrigin origin) {
    for (const StoredBranch& b : branches)
      if (b.origin == origin) return &b;
    return nullptr;
  }
  static bool has_children(const std::vector<StoredBranch>& branches, int pitchfork_label) {
    return std::any_of(branches.begin(), branches.end(),
                       [&](const StoredBranch& b) { return b.parent_label == pitchfork_label; });
  }

  // A run for one job; its progress reports carry the store's ids (job branch -> store branch;
  // unlisted: 0) and labels (shifted by label_offset).
  ContinuationRun make_run(const Eigen::VectorXd& parameters, int max_points, std::map<int, int> ids, int label_offset) {
    ContinuationSettings settings = settings_.continuation;
    if (max_points > 0) settings.max_points = max_points;
    StepCallback relay;
    if (observer_.on_step)
      relay = [this, ids = std::move(ids), label_offset](const StepReport& r) {
        StepReport mapped = r;
        const auto it = ids.find(r.branch);
        mapped.branch = it == ids.end() ? 0 : it->second;
        SpecialPoint special;
        if (r.special) {
          special = *r.special;
          special.label += label_offset;
          special.branch = mapped.branch;
          mapped.special = &special;
        }
        observer_.on_step(mapped);
      };
    return ContinuationRun(model_, parameters, settings, std::move(relay));
  }

  // The pitchforks of the symmetric branches stored so far, where asymmetric branches end.
  void add_known_pitchforks(ContinuationRun& run) const {
    for (int label : symmetric_pitchforks(store_.branches()))
      run.add_known_pitchfork(pitchfork_point(label, store_.labelled_orbit(label)));
  }

  // The start orbit: the first point of a branch traced from it, else `start` (nothing traced yet).
  Orbit start_from_store(const std::function<Orbit()>& start) const {
    const std::vector<StoredBranch> stored = store_.branches();
    for (BranchOrigin origin : {BranchOrigin::up, BranchOrigin::down})
      if (const StoredBranch* b = with_origin(stored, origin); b && !b->points.empty())
        return store_.labelled_orbit(b->points.front().label);
    return start();
  }

  void trace_from_start(const Orbit& start, int direction, BranchOrigin origin) {
    const int id = static_cast<int>(store_.branches().size()) + 1, offset = store_.next_label() - 1;
    ContinuationRun run = make_run(start.parameters, 0, {{1, id}}, offset);
    spdlog::debug("job: trace {} from {} = {:.6g}", to_string(origin), settings_.continuation.parameter,
                  start.parameters[free_]);
    run.trace(start.system, start.u, direction);
    store_.add(run.branches().back(), 0, origin, offset);
    store_.job_finished();
  }

  // Continues an interrupted branch from its last point (labelled "end"; its stored orbit holds
  // the exact discretisation), in the direction the branch was going.
  void continue_branch(int id) {
    const std::vector<StoredBranch> stored = store_.branches();
    const StoredBranch& b = stored.at(static_cast<size_t>(id - 1));
    const int label = b.points.back().label;
    if (label <= 0) throw Error("branch " + std::to_string(id) + " has no labelled last point to resume from");
    const int remaining = settings_.continuation.max_points - static_cast<int>(b.points.size()) + 1;
    if (remaining < 2) {
      store_.set_stop(id, StopReason::max_points, "reached the maximum number of points");
      return;
    }
    int direction = b.origin == BranchOrigin::down ? -1 : +1;
    if (b.points.size() >= 2) {
      const double last = b.points.back().parameter, before = b.points[b.points.size() - 2].parameter;
      if (last != before) direction = last > before ? +1 : -1;
    }
    const Orbit from = store_.labelled_orbit(label);
    spdlog::info("resuming branch {} from label {} ({} = {:.6g}, {})", id, label, settings_.continuation.parameter,
                 from.parameters[free_], direction > 0 ? "increasing" : "decreasing");
    const int offset = store_.next_label() - 2;  // the run's label 1 is the resumed point itself, dropped
    ContinuationRun run = make_run(from.parameters, remaining, {{1, id}}, offset);
    add_known_pitchforks(run);
    run.trace(from.system, from.u, direction);
    store_.add(run.branches().back(), id, b.origin, offset);
    store_.job_finished();
  }

  // The branches as ContinuationRun::switch_at sees them (its parent's points and pitchforks,
  // each branch's formulation, end and stop reason): parameters only, no orbits.
  std::vector<Branch> placeholders(const std::vector<StoredBranch>& stored) const {
    std::vector<Branch> out;
    for (const StoredBranch& s : stored) {
      Branch b;
      b.id = s.id;
      b.parent = s.parent;
      b.parent_label = s.parent_label;
      b.symmetry = s.symmetry;
      b.parameter = settings_.continuation.parameter;
      b.stop = s.stop;
      b.stop_message = s.stop_message;
      for (const StoredPoint& p : s.points) {
        BranchPoint pt;
        pt.p = parameters_;
        pt.p[free_] = p.parameter;
        pt.label = p.label;
        pt.label_type = p.label_type;
        b.points.push_back(std::move(pt));
      }
      for (const StoredPitchfork& p : s.pitchforks) {
        SpecialPoint sp;
        sp.label = p.label;
        sp.type = SpecialPointType::pitchfork;
        sp.branch = s.id;
        sp.index = index_of_label(s, p.label);
        sp.stable_before = p.stable_before;
        sp.stable_after = p.stable_after;
        sp.criticality = p.criticality;
        b.special_points.push_back(std::move(sp));
      }
      out.push_back(std::move(b));
    }
    return out;
  }

  // Branch switching at pitchfork `label`; `targets` (resume): sign -> an interrupted branch that
  // holds only its start, to be continued by the new branch of that sign (the other is dropped).
  void switch_at(int label, const std::map<int, int>& targets) {
    const std::vector<StoredBranch> stored = store_.branches();
    const StoredBranch* parent = nullptr;
    const StoredPitchfork* described = nullptr;
    for (const StoredBranch& b : stored)
      for (const StoredPitchfork& p : b.pitchforks)
        if (p.label == label) parent = &b, described = &p;
    if (!described) throw Error("pitchfork " + std::to_string(label) + " is not among the stored special points");
    const Orbit at = store_.labelled_orbit(label);
    SpecialPoint sp = pitchfork_point(label, at);
    sp.branch = parent->id;
    sp.index = index_of_label(*parent, label);
    sp.stable_before = described->stable_before;
    sp.stable_after = described->stable_after;

    const size_t before = stored.size();
    const int offset = store_.next_label() - 1;
    std::map<int, int> ids;
    int next_id = static_cast<int>(before) + 1;
    for (int k = 0; k < 2; ++k) {
      const int sign = k == 0 ? +1 : -1;
      ids[static_cast<int>(before) + 1 + k] = targets.empty() ? next_id++ : (targets.count(sign) ? targets.at(sign) : 0);
    }
    ContinuationRun run = make_run(parameters_, 0, ids, offset);
    add_known_pitchforks(run);
    run.branches() = placeholders(stored);
    spdlog::debug("job: branch switching at pitchfork {} ({} = {:.6g})", label, settings_.continuation.parameter,
                  at.parameters[free_]);
    run.switch_at(sp);
    // The criticality found by the probe belongs to the pitchfork's record.
    for (const Branch& placeholder : run.branches())
      for (const SpecialPoint& s : placeholder.special_points)
        if (s.label == label && !s.criticality.empty()) store_.set_criticality(label, s.criticality);
    for (size_t k = before; k < run.branches().size(); ++k) {
      const int sign = k == before ? +1 : -1;
      const BranchOrigin origin = sign > 0 ? BranchOrigin::switch_plus : BranchOrigin::switch_minus;
      Branch& b = run.branches()[k];
      b.parent = sp.branch;
      b.parent_label = label;
      if (targets.empty())
        store_.add(b, 0, origin, offset);
      else if (targets.count(sign))
        store_.add(b, targets.at(sign), origin, offset);
    }
    if (run.branches().size() == before && !interrupted())  // covered meanwhile by a branch ending here
      for (const auto& [sign, id] : targets)
        store_.set_stop(id, StopReason::not_continued, "not continued: another branch already ends on this pitchfork");
    if (!interrupted()) store_.mark_switched(label);
    store_.job_finished();
  }

  const Model& model_;
  const Eigen::VectorXd& parameters_;
  const DiagramSettings& settings_;
  DiagramStore& store_;
  const DiagramRunObserver& observer_;
  int free_;
};

}  // namespace

std::vector<FollowedCurve> run_diagram(const Model& model, const Eigen::VectorXd& parameters,
                                       const DiagramSettings& settings, DiagramStore& store,
                                       const std::function<Orbit()>& start, const DiagramRunObserver& observer) {
  if (auto violations = settings.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  DiagramJobs jobs(model, parameters, settings, store, observer);
  jobs.run_all(start);
  return jobs.follow();
}

}  // namespace swimcont

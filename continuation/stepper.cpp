#include "continuation/stepper.hpp"

#include "continuation/branch_switching.hpp"
#include "continuation/corrector.hpp"
#include "continuation/test_functions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace swimcont::detail {

std::vector<size_t> storage_order(const std::vector<double>& arclength) {
  std::vector<size_t> order(arclength.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return arclength[a] < arclength[b]; });
  // Runs of coincident events (each within 1e-9 of the run's first), in the order of their tests.
  for (size_t first = 0; first < order.size();) {
    const double start = arclength[order[first]];
    size_t end = first + 1;
    while (end < order.size() && arclength[order[end]] - start <= 1e-9 * std::max(std::abs(start), std::abs(arclength[order[end]])))
      ++end;
    std::sort(order.begin() + static_cast<std::ptrdiff_t>(first), order.begin() + static_cast<std::ptrdiff_t>(end));
    first = end;
  }
  return order;
}

void set_stop(Branch& branch, StopReason reason, std::string message) {
  branch.stop = reason;
  branch.stop_message = std::move(message);
}

// A branch that has ended, whatever the reason: its last point labelled "end" (unless it is a
// labelled point already), and the callback told once.
void finish_branch(Branch& branch, int& next_label, const StepCallback& callback) {
  if (!branch.points.empty() && branch.points.back().label == 0) {
    branch.points.back().label = next_label++;
    branch.points.back().label_type = "end";
  }
  if (callback) {
    StepReport r;
    r.branch = branch.id;
    r.finished = &branch;
    callback(r);
  }
}

namespace {

// One branch, traced step by step (BifurcationKit's PALC iterator, in parts): the stepper
// (advance: predictor, corrector, step halving; control_step), the branch ends (branch_end),
// the events between two points (detect_events: the test functions of test_functions.hpp,
// located through an EventLocator; stored by store_special_points) and the mesh
// (adapt_mesh_if_due). `start_tangent` set means the start is a branch point (no correction
// there, no detection on the first step) and the first step follows that tangent.
class BranchTracer {
 public:
  BranchTracer(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch, int& next_label,
               const StepCallback& callback, const std::atomic<bool>* interrupt)
      : impl_(impl),
        settings_(settings),
        branch_(branch),
        next_label_(next_label),
        callback_(callback),
        interrupt_(interrupt),
        N_(impl.N),
        locator_(impl),
        tests_(test_functions(settings, impl.system->symmetry() == OrbitSymmetry::half_period)) {}

  void trace(const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent, double first_step) {
    if (!start(u0, lambda0, start_tangent)) return;
    ds_ = first_step > 0 ? first_step : settings_.ds;
    skip_detection_ = start_tangent != nullptr;
    for (int step = 1; step < settings_.max_points; ++step) {
      if (interrupt_ && interrupt_->load()) {
        set_stop(branch_, StopReason::interrupted, "interrupted");
        break;
      }
      PointState current;
      int its = -1;
      if (!advance(current, its)) break;
      const int plain_iterations = impl_.plain_iterations;  // of the accepted step's correction
      const bool at_end = branch_end(current);
      std::vector<std::pair<double, PointState>> found;  // (arclength from previous, node)
      std::vector<SpecialPoint> specials;
      detect_events(current, found, specials);
      skip_detection_ = false;
      if (store_special_points(found, specials, step)) break;
      if (at_end) {
        current.point.label = next_label_++;
        current.point.label_type = "end";
      }
      branch_.points.push_back(current.point);
      report(current, step, ds_, nullptr);
      if (at_end) break;
      control_step(plain_iterations);
      tangent_ = current.point.tangent;
      previous_ = std::move(current);
      adapt_mesh_if_due();
      if (step + 1 >= settings_.max_points)
        set_stop(branch_, StopReason::max_points, "reached the maximum number of points");
    }
    if (branch_.stop == StopReason::none)
      set_stop(branch_, StopReason::max_points, "reached the maximum number of points");
    finish_branch(branch_, next_label_, callback_);
  }

 private:
  // The first point: corrected at the start parameter (its tangent from the natural
  // parametrisation), or given with its tangent (a branch switched onto). False: no start.
  bool start(const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent) {
    const CountCorrectionsAs counted(CorrectionUse::start);
    Eigen::VectorXd u = u0;
    double lambda = lambda0;
    impl_.set_scale(lambda);
    int iterations = 0;
    if (!start_tangent) {
      Eigen::VectorXd natural = Eigen::VectorXd::Zero(N_ + 1);
      natural[N_] = 1.0;
      iterations = impl_.correct(u, lambda, natural, lambda, 4 * settings_.newton_max_iterations);
      if (iterations < 0) {
        set_stop(branch_, StopReason::start_not_converged,
                 "the start orbit did not converge (Newton failed at the start parameter)");
        return false;
      }
      Eigen::VectorXd reference = Eigen::VectorXd::Zero(N_ + 1);
      reference[N_] = settings_.direction >= 0 ? 1.0 : -1.0;
      if (!impl_.tangent(u, lambda, reference, tangent_)) {
        set_stop(branch_, StopReason::singular_start, "singular Jacobian at the start point");
        return false;
      }
    } else {
      tangent_ = *start_tangent / impl_.norm(*start_tangent);
    }

    previous_ = impl_.make_node(u, lambda, tangent_, iterations, 0.0);
    previous_.point.label = next_label_++;
    previous_.point.label_type = "start";
    branch_.points.push_back(previous_.point);
    report(previous_, 0, 0.0, nullptr);
    return true;
  }

  // The stepper: tangent predictor, pseudo-arclength corrector, the step halved on failure
  // down to ds_min (then the branch ends with that reason: false).
  bool advance(PointState& current, int& its) {
    // The norm's parameter weight follows the parameter (log scale), so the tangent is
    // renormalised in this step's norm.
    const CountCorrectionsAs counted(CorrectionUse::step);
    impl_.set_scale(previous_.lambda);
    tangent_ /= impl_.norm(tangent_);
    Eigen::VectorXd next_u;
    double next_lambda = 0.0;
    Eigen::VectorXd next_tangent;
    while (true) {
      next_u = previous_.point.u + ds_ * tangent_.head(N_);
      next_lambda = previous_.lambda + ds_ * tangent_[N_];
      const Eigen::VectorXd border = impl_.weighted(tangent_);
      const double c = border.head(N_).dot(next_u) + border[N_] * next_lambda;
      its = impl_.correct(next_u, next_lambda, border, c);
      bool ok = its >= 0 && impl_.tangent(next_u, next_lambda, tangent_, next_tangent, true);
      // A tangent that turns sharply means the corrector jumped: take a smaller step.
      if (ok && impl_.weighted(tangent_).dot(next_tangent) < 0.9 && ds_ > settings_.ds_min * 4) ok = false;
      if (ok) break;
      ds_ *= 0.5;
      if (ds_ < settings_.ds_min) {
        char where[128];
        std::snprintf(where, sizeof where, "ds_min = %g at %s = %.10g", settings_.ds_min, settings_.parameter.c_str(),
                      previous_.lambda);
        set_stop(branch_, StopReason::step_below_minimum,
                 std::string("Newton did not converge even with the minimum step ") + where +
                     (impl_.last_failure.empty() ? "" : " (last failure: " + impl_.last_failure + ")"));
        return false;
      }
    }

    current = impl_.make_node(next_u, next_lambda, next_tangent, its, ds_);
    return true;
  }

  // Step control: grow after easy corrections, shrink after hard ones, counted as the plain
  // test (an update below the tolerance) counts them: the thresholds are calibrated on it, and
  // fed the contraction bound's one-fewer counts they grow the steps sooner, which moved the
  // events of the examples (docs/benchmarks.md, "The corrector's stopping test").
  void control_step(int its) {
    if (its <= 3)
      ds_ = std::min(ds_ * 1.5, settings_.ds_max);
    else if (its >= 6)
      ds_ = std::max(ds_ * 0.6, settings_.ds_min);
  }

  // Where the branch ends on this step, with current moved onto that end exactly and the stop
  // reason set: each end check in turn (a new kind of end is one more check here).
  bool branch_end(PointState& current) {
    return ends_on_known_pitchfork(current) || ends_on_range_bound(current) || closes_modulo_angles(current);
  }

  // An asymmetric branch reaching the symmetric one at a pitchfork located there before
  // (end_at_known_pitchfork, branch_switching.hpp).
  bool ends_on_known_pitchfork(PointState& current) {
    PointState pitchfork_end;
    if (skip_detection_ || !end_at_known_pitchfork(impl_, previous_, current, pitchfork_end)) return false;
    N_ = impl_.N;  // the end's mesh
    current = std::move(pitchfork_end);
    set_stop(branch_, StopReason::meets_symmetric_branch,
             "reached the symmetric branch at a pitchfork (" + settings_.parameter + " = " +
                 std::to_string(current.lambda) + ")");
    return true;
  }

  // A bound of the range of the free parameter.
  bool ends_on_range_bound(PointState& current) {
    if (in_range(current.lambda)) return false;
    const double bound = current.lambda > settings_.upper ? settings_.upper : settings_.lower;
    const CountCorrectionsAs counted(CorrectionUse::range_end);
    if (std::optional<PointState> end = locator_.at_parameter(previous_, current, bound)) current = std::move(*end);
    set_stop(branch_, StopReason::range_end,
             std::string("reached the ") + (bound == settings_.upper ? "upper" : "lower") + " bound of " +
                 settings_.parameter);
    return true;
  }

  // The events between previous and current: the test functions that change sign on the step
  // (fold, branch point or pitchfork, period doubling, torus, zeros and extrema of measures,
  // user points), each located and classified (docs/theory.md section 7). The crossings are
  // all decided before the first location.
  void detect_events(const PointState& current, std::vector<std::pair<double, PointState>>& found,
                     std::vector<SpecialPoint>& specials) {
    const StepContext step{previous_, current, *impl_.system, settings_, branch_.id};
    const bool detecting = settings_.detect_bifurcations && !skip_detection_;
    std::vector<const TestFunction*> crossed;
    for (const auto& test : tests_)
      if ((detecting || !test->is_detection()) && test->crossed(step)) crossed.push_back(test.get());
    for (const TestFunction* test : crossed) {
      const CountCorrectionsAs counted(location_use(test->type()));
      std::optional<LocatedEvent> located = test->locate(locator_, step);
      if (!located) continue;
      std::optional<SpecialPoint> sp = test->classify(step, located->point);
      if (!sp) continue;
      found.emplace_back(located->sigma, std::move(located->point));
      specials.push_back(std::move(*sp));
    }
  }

  // Stores the located points in arclength order (those beyond an end on the symmetric branch
  // dropped); true when the branch ended there.
  bool store_special_points(std::vector<std::pair<double, PointState>>& found, std::vector<SpecialPoint>& specials,
                            int step) {
    std::vector<double> arclength(found.size());
    for (size_t i = 0; i < found.size(); ++i) arclength[i] = found[i].first;
    const std::vector<size_t> order = storage_order(arclength);
    bool stop_here = false;
    double end_sigma = std::numeric_limits<double>::infinity();  // where the branch meets the symmetric one
    for (size_t i = 0; i < specials.size(); ++i)
      if (specials[i].meets_symmetric_branch) end_sigma = std::min(end_sigma, found[i].first);
    for (size_t i : order) {
      SpecialPoint& sp = specials[i];
      if (found[i].first > end_sigma || (found[i].first == end_sigma && !sp.meets_symmetric_branch))
        continue;  // beyond the end of the branch
      sp.label = next_label_++;
      sp.point.label = sp.label;
      sp.point.label_type = to_string(sp.type);
      sp.index = static_cast<int>(branch_.points.size());
      if (sp.meets_symmetric_branch) {
        // Not a special point of its own: the pitchfork is already on the symmetric branch.
        sp.point.label_type = "end";
        branch_.points.push_back(sp.point);
        stop_here = true;
        set_stop(branch_, StopReason::meets_symmetric_branch,
                 "reached the symmetric branch at a pitchfork (" + settings_.parameter + " = " +
                     std::to_string(sp.point.p[impl_.k]) + ")");
        break;
      }
      branch_.points.push_back(sp.point);
      branch_.special_points.push_back(sp);
      report(found[i].second, step, ds_, &branch_.special_points.back());
    }
    return stop_here;
  }

  void adapt_mesh_if_due() {
    // The mesh: NTST grows where the estimated error exceeds the tolerance, an uneven mesh is
    // redistributed; the point is re-solved on the new mesh (else the old one is kept).
    if (settings_.adapt_mesh_every > 0 && ++accepted_since_adapt_ >= settings_.adapt_mesh_every) {
      accepted_since_adapt_ = 0;
      const int ntst = impl_.mesh_intervals_needed(previous_.point.u);
      if (ntst > 0) {
        const CountCorrectionsAs counted(CorrectionUse::mesh);
        auto adapted = std::make_shared<CollocationSystem>(
            impl_.model, adapt_mesh(*impl_.system, previous_.point.u, ntst), impl_.system->symmetry(),
            impl_.system->winding());
        previous_.point.tangent = tangent_;
        if (impl_.move_node(adapted, previous_)) {
          tangent_ = previous_.point.tangent;
          N_ = impl_.N;
        }
      }
    }
  }

  void report(const PointState& node, int step, double ds, const SpecialPoint* special) {
    if (!callback_) return;
    StepReport r;
    r.branch = branch_.id;
    r.step = step;
    r.parameter = node.lambda;
    r.norm = orbit_norm(*impl_.system, node.point.u);
    r.ds = ds;
    r.newton_iterations = node.point.newton_iterations;
    r.max_multiplier = node.point.multipliers.largest_modulus();
    r.stable = node.point.stable;
    r.special = special;
    r.finished = nullptr;
    callback_(r);
  }

  bool in_range(double l) const { return l >= settings_.lower && l <= settings_.upper; }

  // True (and the stop set) when the branch has come back to its start shifted by m_i P_i in
  // angle state i (docs/theory.md section 12): z and z + P_i e_i are one orbit, so in the lift the
  // branch would repeat itself for ever, shifted lap by lap. The shift m is the drift of the
  // states' means since the start, rounded; the branch has closed when the chord from the previous
  // point to this one passes within a fifth of its length of the shifted start (continuation norm).
  bool closes_modulo_angles(const PointState& current) {
    if (skip_detection_) return false;
    const std::vector<AngleState>& angles = impl_.model.angle_states();
    if (angles.empty() || branch_.points.empty()) return false;
    const BranchPoint& first = branch_.points.front();
    const Eigen::VectorXd& mean_now = current.point.measures.mean_state;
    const Eigen::VectorXd& mean_start = first.measures.mean_state;
    if (mean_now.size() != mean_start.size() || mean_now.size() == 0) return false;
    const CollocationSystem& system = *current.point.system;
    const int n = system.state_dimension();
    Eigen::VectorXd shift = Eigen::VectorXd::Zero(n);
    for (const AngleState& a : angles)
      shift[a.state] = std::round((mean_now[a.state] - mean_start[a.state]) / a.period) * a.period;
    if (!(shift.array() != 0.0).any()) return false;
    if (shifted_start_system_ != current.point.system) {  // the start on this mesh (once per mesh)
      start_on_mesh_ = first.system->transfer(first.u, system);
      shifted_start_system_ = current.point.system;
    }
    const int N = system.size();
    if (previous_.point.u.size() != N) return false;
    Eigen::VectorXd target(N + 1), chord(N + 1), from_previous(N + 1);
    for (int q = 0; q < N; q += n) target.segment(q, n) = start_on_mesh_.segment(q, n) + shift;
    target[N] = first.p[impl_.k];
    chord << current.point.u - previous_.point.u, current.lambda - previous_.lambda;
    from_previous << target.head(N) - previous_.point.u, target[N] - previous_.lambda;
    const double length2 = impl_.weighted(chord).dot(chord);
    if (!(length2 > 0.0)) return false;
    const double along = impl_.weighted(chord).dot(from_previous) / length2;
    const Eigen::VectorXd off = from_previous - along * chord;
    if (along < -0.2 || along > 1.2 || impl_.norm(off) > 0.2 * std::sqrt(length2)) return false;
    std::string by;
    for (const AngleState& a : angles)
      if (shift[a.state] != 0.0) {
        char text[96];
        std::snprintf(text, sizeof text, "%s%+g x %g in %s", by.empty() ? "" : ", ", shift[a.state] / a.period,
                      a.period, impl_.model.state_names()[static_cast<size_t>(a.state)].c_str());
        by += text;
      }
    char where[128];
    std::snprintf(where, sizeof where, " (%s = %.10g)", settings_.parameter.c_str(), current.lambda);
    set_stop(branch_, StopReason::closes_modulo_2pi,
             "the branch closes modulo 2 pi: back at its start orbit shifted by " + by + where);
    return true;
  }

  ContinuationRun::Impl& impl_;
  const ContinuationSettings& settings_;
  Branch& branch_;
  int& next_label_;
  const StepCallback& callback_;
  const std::atomic<bool>* interrupt_;
  int N_;  // unknowns of the current mesh (NTST may grow)
  PointState previous_;
  Eigen::VectorXd tangent_;
  double ds_ = 0.0;
  bool skip_detection_ = false;
  int accepted_since_adapt_ = 0;
  // closes_modulo_angles: the branch's first orbit transferred to the mesh of shifted_start_system_.
  std::shared_ptr<const CollocationSystem> shifted_start_system_;
  Eigen::VectorXd start_on_mesh_;
  EventLocator locator_;
  std::vector<std::unique_ptr<TestFunction>> tests_;  // this branch's, in location order
};

}  // namespace

void trace_branch(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch,
                  const BranchStart& start, int& next_label, const StepCallback& callback) {
  try {
    BranchTracer(impl, settings, branch, next_label, callback, settings.interrupt)
        .trace(start.u, start.lambda, start.tangent, start.first_step);
  } catch (const Error& e) {
    // An error the tracer does not handle itself (a model that cannot be evaluated outside the
    // corrector: observables, multipliers) ends the branch like a numerical stop: the points so
    // far stand and the reason is stated (never lose a branch to one error).
    set_stop(branch, StopReason::error, std::string("stopped by an error: ") + e.what());
    finish_branch(branch, next_label, callback);
  }
}

}  // namespace swimcont::detail

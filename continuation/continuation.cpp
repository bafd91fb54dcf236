#include "continuation/continuation.hpp"

#include "continuation/corrector.hpp"
#include "continuation/stepper.hpp"
#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

// The continuation of one parameter in units: this file (the run, its settings, the result
// types' names), corrector.hpp (Newton, tangents, multipliers: ContinuationRun::Impl),
// stepper.cpp (one branch step by step), test_functions.cpp (the events: one TestFunction per
// kind of special point, their detection and location) and branch_switching.cpp (pitchforks).

namespace swimcont {

const char* to_string(SpecialPointType type) {
  switch (type) {
    case SpecialPointType::fold: return "fold";
    case SpecialPointType::pitchfork: return "pitchfork";
    case SpecialPointType::period_doubling: return "period_doubling";
    case SpecialPointType::torus: return "torus";
    case SpecialPointType::zero: return "zero";
    case SpecialPointType::extremum: return "extremum";
    case SpecialPointType::user: return "user";
    case SpecialPointType::branch_point: return "branch_point";
  }
  return "?";
}

namespace {
constexpr StopReason kStopReasons[] = {StopReason::none,           StopReason::range_end,
                                       StopReason::meets_symmetric_branch, StopReason::max_points,
                                       StopReason::step_below_minimum, StopReason::start_not_converged,
                                       StopReason::singular_start, StopReason::interrupted,
                                       StopReason::error,          StopReason::closes_modulo_2pi,
                                       StopReason::not_continued,  StopReason::closed_curve};

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::range_end: return "range_end";
    case StopReason::meets_symmetric_branch: return "meets_symmetric_branch";
    case StopReason::max_points: return "max_points";
    case StopReason::step_below_minimum: return "step_below_minimum";
    case StopReason::start_not_converged: return "start_not_converged";
    case StopReason::singular_start: return "singular_start";
    case StopReason::interrupted: return "interrupted";
    case StopReason::error: return "error";
    case StopReason::closes_modulo_2pi: return "closes_modulo_2pi";
    case StopReason::not_continued: return "not_continued";
    case StopReason::closed_curve: return "closed_curve";
  }
  return "?";
}

std::optional<StopReason> parse_stop_reason(std::string_view text) {
  for (StopReason r : kStopReasons)
    if (text == to_string(r)) return r;
  return std::nullopt;
}

bool is_regular_end(StopReason reason) {
  return reason == StopReason::range_end || reason == StopReason::meets_symmetric_branch ||
         reason == StopReason::closes_modulo_2pi || reason == StopReason::closed_curve;
}

double orbit_norm(const CollocationSystem& system, const Eigen::VectorXd& u) {
  const Eigen::VectorXd& w = system.inner_product_weights();
  return std::sqrt(w.dot(u.cwiseProduct(u)) / system.mesh().span());
}

namespace detail {

SymmetryGap symmetry_gap(const CollocationSystem& system, const Eigen::VectorXd& u, int samples) {
  const Eigen::VectorXd& sign = *system.model().symmetry_sign();
  const int n = system.state_dimension();
  SymmetryGap out;
  out.gap.resize(static_cast<Eigen::Index>(samples) * n);
  for (int k = 0; k < samples; ++k) {
    const double s = 0.5 * k / samples;
    const Eigen::VectorXd z = system.evaluate(u, s);
    out.gap.segment(k * n, n) = system.evaluate(u, s + 0.5) - sign.cwiseProduct(z);
    out.scale = std::max(out.scale, z.cwiseAbs().maxCoeff());
  }
  return out;
}

}  // namespace detail

CorrectorCounts& corrector_counts() {
  static CorrectorCounts counts;
  return counts;
}

const char* to_string(CorrectionUse use) {
  switch (use) {
    case CorrectionUse::start: return "start";
    case CorrectionUse::step: return "step";
    case CorrectionUse::mesh: return "mesh";
    case CorrectionUse::fold: return "fold";
    case CorrectionUse::branch: return "branch";
    case CorrectionUse::doubling: return "doubling";
    case CorrectionUse::torus: return "torus";
    case CorrectionUse::zero: return "zero";
    case CorrectionUse::extremum: return "extremum";
    case CorrectionUse::user: return "user";
    case CorrectionUse::range_end: return "range_end";
    case CorrectionUse::other: return "other";
  }
  return "?";
}

CorrectionUse location_use(SpecialPointType type) {
  switch (type) {
    case SpecialPointType::fold: return CorrectionUse::fold;
    case SpecialPointType::pitchfork:
    case SpecialPointType::branch_point: return CorrectionUse::branch;
    case SpecialPointType::period_doubling: return CorrectionUse::doubling;
    case SpecialPointType::torus: return CorrectionUse::torus;
    case SpecialPointType::zero: return CorrectionUse::zero;
    case SpecialPointType::extremum: return CorrectionUse::extremum;
    case SpecialPointType::user: return CorrectionUse::user;
  }
  return CorrectionUse::other;
}

namespace {
thread_local CorrectionUse current_use = CorrectionUse::other;
}

CorrectionUse current_correction_use() { return current_use; }

CountCorrectionsAs::CountCorrectionsAs(CorrectionUse use) : previous_(current_use) { current_use = use; }
CountCorrectionsAs::~CountCorrectionsAs() { current_use = previous_; }

double asymmetry(const CollocationSystem& system, const Eigen::VectorXd& u) {
  if (!system.model().symmetry_sign()) return std::numeric_limits<double>::infinity();
  if (system.symmetry() == OrbitSymmetry::half_period) return 0.0;
  const SymmetryGap g = symmetry_gap(system, u, 4 * system.mesh().ntst());
  return g.gap.cwiseAbs().maxCoeff() / std::max(g.scale, 1e-300);
}

std::span<const FieldRule<ContinuationSettings>> ContinuationSettings::field_rules() {
  using S = ContinuationSettings;
  static const FieldRule<S> rules[] = {
      {"ds", &S::ds, greater_than(0)},
      {"ds_min", &S::ds_min, greater_than(0)},
      {"ds_max", &S::ds_max, greater_than(0)},
      {"max_points", &S::max_points, at_least(2)},
      {"newton_tolerance", &S::newton_tolerance, greater_than(0)},
      {"newton_max_iterations", &S::newton_max_iterations, at_least(1).at_most(100)},
      {"locate_tolerance", &S::locate_tolerance, greater_than(0)},
      {"stability_tolerance", &S::stability_tolerance, at_least(0)},
      {"adapt_mesh_every", &S::adapt_mesh_every, at_least(0), "0: never"},
      {"mesh_tolerance", &S::mesh_tolerance, at_least(0), "0: NTST fixed"},
      {"max_ntst", &S::max_ntst, at_least(2)},
      {"threads", &S::threads, at_least(0), "0: all cores"},
      {"switch_step", &S::switch_step, greater_than(0)},
  };
  return rules;
}

std::vector<SettingsViolation> ContinuationSettings::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  auto check = [&](bool ok, const char* field, std::string problem) {
    if (!ok) out.push_back({field, std::move(problem)});
  };
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  check(!parameter.empty(), "parameter", "names no parameter");
  check(lower < upper, "lower", "the range is empty: lower (" + text(lower) + ") must be below upper (" + text(upper) + ")");
  check(!log_scale || lower > 0, "log_scale", "a log scale needs a positive range (lower " + text(lower) + ")");
  check(direction == 1 || direction == -1, "direction", "is +1 or -1, not " + std::to_string(direction));
  check(ds_min <= ds && ds <= ds_max, "ds",
        "needs min <= initial <= max (min " + text(ds_min) + ", max " + text(ds_max) + ")");
  const std::string solver_problem = linear_solver_name_problem(linear_solver);
  check(solver_problem.empty(), "linear_solver", solver_problem);
  return out;
}

ContinuationRun::ContinuationRun(const Model& model, Eigen::VectorXd parameters, ContinuationSettings settings,
                                 StepCallback callback)
    : model_(model), parameters_(std::move(parameters)), settings_(std::move(settings)),
      callback_(std::move(callback)) {
  if (auto violations = settings_.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  free_index_ = model_.parameter_index(settings_.parameter);
  if (settings_.log_scale && !(parameters_[free_index_] > 0.0))
    throw Error("continuation in log scale needs a positive '" + settings_.parameter + "'");
  impl_ = std::make_unique<Impl>(model_, settings_, free_index_, parameters_);
}

ContinuationRun::~ContinuationRun() = default;

bool ContinuationRun::interrupted() const { return settings_.interrupt && settings_.interrupt->load(); }

Branch& ContinuationRun::trace(std::shared_ptr<const CollocationSystem> system, const Eigen::VectorXd& u0,
                               int direction) {
  Branch branch;
  ContinuationSettings settings = settings_;
  if (direction != 0) settings.direction = direction;
  branch.id = static_cast<int>(branches_.size()) + 1;
  branch.symmetry = system->symmetry();
  branch.parameter = settings_.parameter;
  impl_->use(std::move(system));
  detail::trace_branch(*impl_, settings, branch, {u0, parameters_[free_index_]}, next_label_, callback_);
  if (branch.symmetry == OrbitSymmetry::half_period)
    for (const SpecialPoint& sp : branch.special_points)
      if (sp.type == SpecialPointType::pitchfork) add_known_pitchfork(sp);
  branches_.push_back(std::move(branch));
  return branches_.back();
}

}  // namespace swimcont

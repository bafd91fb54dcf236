// Pseudo-arclength continuation of periodic orbits of a forced ODE in one parameter
// (Keller's method, as in AUTO-07p and BifurcationKit's `continuation`), with test functions
// for folds, pitchforks, period doublings, tori and observable zeros and extrema, each
// located to a tolerance, and user points sampled exactly (AUTO's UZ).
//
//   ContinuationSettings settings;            // what to follow, how far, what to detect
//   settings.parameter = "omega"; settings.lower = 0.085; settings.upper = 10;
//   ContinuationRun run(model, p0, settings);
//   Branch& b = run.trace(system, u0);       // one branch from a converged orbit
//   run.switch_at(b.special_points[0]);      // the two branches born at a pitchfork
#pragma once

#include "continuation/branch.hpp"
#include "core/errors.hpp"
#include "core/settings_rules.hpp"
#include "core/sparse_linear_solver.hpp"

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swimcont {

// The settings of a run and their defaults: the single source the front ends read (the YAML
// option table of `swimcont continue` takes its defaults from ContinuationSettings{}).
struct ContinuationSettings {
  // What to follow.
  std::string parameter = "omega";
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool log_scale = false;  // continue in log(parameter): even steps over decades (parameter > 0)
  int direction = +1;      // initial direction of the parameter
  // Step control (arclength in the continuation norm).
  double ds = 0.02;
  double ds_min = 1e-6;
  double ds_max = 0.3;
  int max_points = 2000;   // per branch
  // Newton corrector.
  double newton_tolerance = 1e-10;
  int newton_max_iterations = 8;
  // Detection and location.
  bool detect_bifurcations = true;
  double locate_tolerance = 1e-8;      // in the parameter
  double stability_tolerance = 1e-8;   // |mu| <= 1 + this counts as stable
  std::vector<std::string> zero_observables;      // e.g. d, delta_theta
  std::vector<std::string> extremum_observables;  // e.g. d, V_bar
  std::vector<double> user_points;                // parameter values sampled exactly
  // Mesh: every adapt_mesh_every accepted steps (0: never) the mesh error is estimated; above
  // mesh_tolerance (relative to max |z|; 0: NTST fixed) NTST grows, up to max_ntst (per half
  // period on symmetric branches, twice that on full-period ones), else an uneven mesh is
  // redistributed (equidistribution of the estimate, as AUTO-07p does).
  int adapt_mesh_every = 3;
  double mesh_tolerance = kDefaultMeshTolerance;
  int max_ntst = kDefaultMaxNtst;
  // Linear algebra.
  std::string linear_solver = "condensation";  // or "klu", "umfpack" (docs/benchmarks.md)
  // Threads for the per-interval work (model evaluations, the condensation's local
  // eliminations, the measures' quadrature: core/thread_pool.hpp); 0: all cores (or the
  // process default, set_default_thread_count). Results are bitwise the same for any count.
  int threads = 0;
  // Branch switching: the size of the first step onto a new branch.
  double switch_step = 0.05;
  // Set by a signal handler: the run stops after the current step.
  const std::atomic<bool>* interrupt = nullptr;

  // The ranges of the numeric fields (core/settings_rules.hpp): positive steps and tolerances,
  // the point, iteration and mesh bounds. The front ends' keys take theirs from here.
  static std::span<const FieldRule<ContinuationSettings>> field_rules();
  // Every violated invariant (the field rules, ds_min <= ds <= ds_max, lower < upper, a positive
  // range on a log scale, the linear solver's name); empty when valid. ContinuationRun refuses
  // settings that have any.
  std::vector<SettingsViolation> validate() const;
};

// One line of progress, after each accepted step.
struct StepReport {
  int branch = 0;
  int step = 0;
  double parameter = 0.0;
  double norm = 0.0;
  double ds = 0.0;
  int newton_iterations = 0;
  double max_multiplier = 0.0;
  bool stable = false;
  const SpecialPoint* special = nullptr;  // set when this report announces a located special point
  const Branch* finished = nullptr;       // set once when a branch ends
};
using StepCallback = std::function<void(const StepReport&)>;

class ContinuationRun {
 public:
  ContinuationRun(const Model& model, Eigen::VectorXd parameters, ContinuationSettings settings,
                  StepCallback callback = {});
  ~ContinuationRun();

  // Traces a branch from the orbit u0 of `system` (corrected first at the start parameter),
  // with the parameter initially increasing (direction +1) or decreasing (-1); 0: settings.direction.
  Branch& trace(std::shared_ptr<const CollocationSystem> system, const Eigen::VectorXd& u0, int direction = 0);
  // Traces the two full-period branches born at a symmetry-breaking pitchfork of a symmetric
  // branch (docs/theory.md section 8); returns their ids (none when an earlier branch already covers it).
  std::vector<int> switch_at(const SpecialPoint& pitchfork);
  // A pitchfork of a symmetric branch traced by another run (the run learns those it traces
  // itself): asymmetric branches that reach it end there, on its orbit, without locating it
  // again (docs/theory.md section 8). Needs the point's system, u and parameters.
  void add_known_pitchfork(const SpecialPoint& pitchfork);

  const std::vector<Branch>& branches() const { return branches_; }
  std::vector<Branch>& branches() { return branches_; }
  const ContinuationSettings& settings() const { return settings_; }
  bool interrupted() const;

  struct Impl;  // linear-algebra workspace and the corrector (continuation.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  const Model& model_;
  Eigen::VectorXd parameters_;
  ContinuationSettings settings_;
  StepCallback callback_;
  int free_index_ = 0;
  std::vector<Branch> branches_;
  int next_label_ = 1;
};

// The Newton work of every continuation run of this process, for benchmarks and tests
// (bench/newton_bench.cpp): corrector calls and their iterations, the location trials' and the
// fixed-parameter solves' included. Relaxed atomic counts, never reset by a run.
// What a corrector call is for: the start of a branch, a step, a mesh move, the location of a
// special point of each kind (trials), a user point or a range end (solved at the parameter), or
// anything else (branch switching, a branch's end on a known pitchfork).
enum class CorrectionUse { start, step, mesh, fold, branch, doubling, torus, zero, extremum, user, range_end, other };
inline constexpr int kCorrectionUses = static_cast<int>(CorrectionUse::other) + 1;
const char* to_string(CorrectionUse use);
// The use a location of a special point of this type counts under.
CorrectionUse location_use(SpecialPointType type);

struct CorrectorCounts {
  std::atomic<long> corrections{0}, iterations{0};
  // Per use: corrector calls, their iterations (failed calls' included), failed calls; for the
  // locations also the locations (EventLocator::zero_of calls) and their trial points.
  struct Use {
    std::atomic<long> corrections{0}, iterations{0}, failures{0}, locations{0}, trials{0};
  };
  Use by_use[kCorrectionUses];
  Use& of(CorrectionUse use) { return by_use[static_cast<int>(use)]; }
};
CorrectorCounts& corrector_counts();
// The use the corrector calls of this thread count under now (CorrectionUse::other unless a
// CountCorrectionsAs is alive).
CorrectionUse current_correction_use();
// Counts the corrector calls of this thread under `use` while alive (nests; restores on exit).
class CountCorrectionsAs {
 public:
  explicit CountCorrectionsAs(CorrectionUse use);
  ~CountCorrectionsAs();
  CountCorrectionsAs(const CountCorrectionsAs&) = delete;
  CountCorrectionsAs& operator=(const CountCorrectionsAs&) = delete;

 private:
  CorrectionUse previous_;
};

// L2 norm over the period of an orbit, sqrt(integral |z|^2 ds): the "norm" of progress lines.
double orbit_norm(const CollocationSystem& system, const Eigen::VectorXd& u);
// Relative distance of a full-period orbit from the symmetric set z(s + 1/2) = S z(s).
double asymmetry(const CollocationSystem& system, const Eigen::VectorXd& u);

}  // namespace swimcont

// swimcont's library API: the one typed interface under every front end (the `swimcont`
// command line, the Python module, the sweep runner). Problem definition and solving are
// separate, as in Ceres and BifurcationKit: a settings struct per call holds the defaults and
// validate(); each call returns typed results (enums for kinds and reasons, a message beside).
//
//   LoadedModel m = load_model({.plugin = "nlink", .options = {{"links", 3}},
//                               .parameters = {{"omega", 0.5}, {"A_1", 1}, {"k_1", 1}}});
//   OrbitSolution start = solve_orbit(*m.model, m.parameters, OrbitSettings{});
//   DiagramSettings s;  s.continuation.parameter = "omega";  s.continuation.lower = 0.085; ...
//   Diagram d = continue_diagram(*m.model, start.orbit, s);      // branches, special points
//   for (const SpecialPoint* p : d.special_points(SpecialPointType::pitchfork)) ...
//
// The types of the results are those of the numerics (continuation/branch.hpp: Branch,
// BranchPoint, SpecialPoint, StopReason; continuation/pitchfork_curve.hpp; continuation/
// gait_optimisation.hpp; core/simulation.hpp). docs/architecture.md shows where each is made.
#pragma once

#include "continuation/branch.hpp"
#include "continuation/continuation.hpp"
#include "continuation/gait_optimisation.hpp"
#include "continuation/pitchfork_curve.hpp"
#include "core/errors.hpp"  // SettingsError, SettingsViolation
#include "core/model.hpp"
#include "core/plugin_loader.hpp"
#include "core/simulation.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace swimcont {

// --- Models ------------------------------------------------------------------------------------

struct ModelSpec {
  std::string plugin;                    // a plugin name, found on the search path...
  std::filesystem::path plugin_file;     // ...or a plugin library's file (then plugin, if given, must match)
  std::vector<std::pair<std::string, int64_t>> options;    // structural options by name; others default
  std::vector<std::pair<std::string, double>> parameters;  // parameter values by name; others default
  std::vector<std::filesystem::path> search_path;          // empty: the default (PluginLoader)
};

struct LoadedModel {
  std::shared_ptr<PluginLibrary> library;
  PluginDescription plugin;
  std::unique_ptr<Model> model;
  Eigen::VectorXd parameters;                            // every parameter, defaults filled in
  std::vector<std::pair<std::string, int64_t>> options;  // every option, defaults filled in
  bool from_plugin_file = false;
};

// A plugin that opened but whose table or instance fails validation (the plugin's fault).
class PluginInstanceError : public PluginError {
 public:
  using PluginError::PluginError;
};

// Loads a plugin and checks the spec against its declarations: unknown option or parameter
// names ("did you mean"), options outside their ranges, parameters outside their bounds, a
// forcing frequency that is not positive and finite. Every mistake at once: SettingsError, fields
// "plugin", "options.<name>", "parameters.<name>" (kind unknown_name or invalid_value). A plugin
// that cannot be found or opened: PluginError; one whose table or instance is invalid:
// PluginInstanceError.
LoadedModel load_model(const ModelSpec& spec);

// Names of the plugins found on a search path (for "did you mean" and --explain).
std::vector<std::string> available_plugins(const PluginLoader& loader);

// The parameter vector of `model` with the named values replaced (SettingsError as above).
Eigen::VectorXd parameters_with(const Model& model, Eigen::VectorXd parameters,
                                const std::vector<std::pair<std::string, double>>& values);

// --- Simulation ----------------------------------------------------------------------------------

// Every violated invariant of a simulation (core/simulation.hpp) from initial_state: periods,
// samples, tolerances and the integrator's bounds, the state's size, a time grid double precision
// resolves (check_time_grid); fields as SimulationOptions names them ("max_periods",
// "integrator.relative_tolerance", "initial_state"). Empty when simulate() may be called.
std::vector<SettingsViolation> validate_simulation(const Model& model, const Eigen::VectorXd& parameters,
                                                   const Eigen::VectorXd& initial_state, const SimulationOptions& options);

// --- One periodic orbit ------------------------------------------------------------------------

// A periodic orbit as the collocation discretises it: the mesh and formulation (full period, or
// half a period of a symmetric orbit, docs/theory.md section 5), the unknowns, every parameter.
struct Orbit {
  std::shared_ptr<const CollocationSystem> system;
  Eigen::VectorXd u;
  Eigen::VectorXd parameters;
};

enum class OrbitSymmetryChoice {
  automatic,  // a symmetric orbit is followed on half a period
  symmetric,  // half a period (the model must declare its symmetry)
  full,       // the full period
};

struct OrbitSettings {
  Eigen::VectorXd initial_state;  // z(0) of the transient; empty: zero
  int transient_periods = 50;     // simulated periods before the orbit is sampled
  OrbitSymmetryChoice symmetry = OrbitSymmetryChoice::automatic;
  int ntst = 50;  // mesh intervals (per period, or per half period when symmetric)
  int ncol = 4;   // collocation points per interval
  // The converged orbit is re-solved on finer meshes until its estimated error (relative to
  // max(1, max |z|)) is within mesh_tolerance, NTST up to max_ntst (or ntst if larger), as
  // continuation's mesh control does; mesh_tolerance 0: NTST stays ntst.
  double mesh_tolerance = kDefaultMeshTolerance;
  int max_ntst = kDefaultMaxNtst;
  int newton_max_iterations = 40;
  IntegratorOptions integrator;
  const std::atomic<bool>* interrupt = nullptr;

  static std::span<const FieldRule<OrbitSettings>> field_rules();  // ntst, ncol, transient_periods, iterations
  std::vector<SettingsViolation> validate() const;  // the field rules, the integrator's, a finite initial_state
};

enum class OrbitStatus {
  converged,             // Newton converged on the collocation equations
  not_converged,         // Newton did not converge from the simulated start
  step_budget_exceeded,  // the transient's integrator ran out of steps (message says which)
  interrupted,           // OrbitSettings::interrupt during the transient
};
const char* to_string(OrbitStatus status);

struct OrbitSolution {
  OrbitStatus status = OrbitStatus::not_converged;
  std::string message;
  Orbit orbit;  // set when converged
  double mesh_error = std::numeric_limits<double>::quiet_NaN();  // the orbit's estimated relative error, when converged
  bool converged() const { return status == OrbitStatus::converged; }
};

// A periodic orbit from a simulated transient refined by Newton on the collocation equations.
// Settings that violate their invariants: SettingsError; a model that fails: ModelEvaluationError.
OrbitSolution solve_orbit(const Model& model, const Eigen::VectorXd& parameters, const OrbitSettings& settings);

// The orbit's measures and Floquet multipliers (docs/theory.md sections 6 and 9).
OrbitMeasures measures_of(const Orbit& orbit);
FloquetMultipliers multipliers_of(const Orbit& orbit);

// --- Continuation in one parameter: a bifurcation diagram -------------------------------------

// ContinuationSettings{} with the defaults that depend on the model: for a swimmer (a model with
// a planar body velocity) the zeros of d and delta_theta and the extrema of d and V_bar are
// detected (docs/theory.md section 9); other models detect none.
ContinuationSettings continuation_defaults(const Model& model);

struct DiagramSettings {
  ContinuationSettings continuation;  // what to follow, steps, detection, mesh
  bool trace_up = true;               // from the start with the parameter increasing
  bool trace_down = true;             // and decreasing
  bool switch_at_pitchforks = true;   // both full-period branches at every symmetric pitchfork
  // The pitchfork curves in (continuation.parameter, follow->second); first and its range are
  // taken from `continuation`.
  std::optional<PitchforkCurveSettings> follow;

  std::vector<SettingsViolation> validate() const;  // continuation.validate() and the curves'
};

// A pitchfork curve and where it starts.
struct FollowedCurve {
  int from_label = 0;  // the pitchfork it was started from
  int direction = +1;  // the second parameter increasing (+1) or decreasing (-1) from there
  PitchforkCurve curve;
};

// The pitchfork curves from each of `pitchforks` in turn (located on symmetric branches, in the
// order given), both ways in settings.second, except from a pitchfork that lies on a curve
// already traced (the two pitchforks of a run in settings.first usually lie on one curve).
// Stops starting curves once settings.interrupt is set. `starting` and `finished` (optional)
// are told around each curve, for progress.
struct PitchforkCurvesObserver {
  std::function<void(const SpecialPoint& from, int direction)> starting;
  std::function<void(const FollowedCurve&)> finished;
};
std::vector<FollowedCurve> follow_pitchforks(const Model& model, const std::vector<SpecialPoint>& pitchforks,
                                             const PitchforkCurveSettings& settings,
                                             const PitchforkCurvesObserver& observer = {});

// BifurcationKit's ContResult for a whole diagram: every branch (points with measures,
// multipliers, stability; special points; the stop reason) and the pitchfork curves.
struct Diagram {
  std::string parameter;
  std::vector<Branch> branches;
  std::vector<FollowedCurve> curves;

  // Special points of every branch in branch order, then along the branch (all types when none
  // is given); user points have type SpecialPointType::user.
  std::vector<const SpecialPoint*> special_points(std::optional<SpecialPointType> type = std::nullopt) const;
  // The point with this label (a special point's, a user point's, a branch end's); null if none.
  const BranchPoint* labelled(int label) const;
  // True when every branch ended regularly (its range, or the symmetric branch it joins).
  bool complete() const;
};

struct DiagramObserver {
  StepCallback on_step;  // after every accepted step; StepReport::finished is set once per branch end
};

// The diagram from `start`: the branch through it (up and down), branch switching at every
// pitchfork of a symmetric branch, then the pitchfork curves: run_diagram
// (swimcont/diagram_run.hpp) with the branches kept in memory, the jobs, ids and labels exactly
// those of `swimcont continue`. SettingsError for invalid settings; numerical failures
// end their branch (Branch::stop) and the diagram goes on.
Diagram continue_diagram(const Model& model, const Orbit& start, const DiagramSettings& settings,
                         const DiagramObserver& observer = {});

// --- Optimisation ------------------------------------------------------------------------------

// The optimum of problem.objective over problem.variables from the orbit `start`.
GaitOptimum optimise(const Orbit& start, const GaitOptimisationProblem& problem, const GaitOptimisationOptions& options,
                     const OptimisationCallback& callback = {});

}  // namespace swimcont

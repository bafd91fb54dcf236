// Optimising a gait: the parameters (frequency, phase lag, amplitudes, stiffnesses, ...) that
// maximise or minimise a measure of the periodic orbit (mean speed V_bar, displacement per
// cycle d, efficiency), within bounds and under bounds on other measures, with Ipopt.
//
// Reduced-space formulation (docs/theory.md section 9 gives the measures): the unknowns are the chosen
// parameters x alone; at each x the periodic orbit u(x) solves the collocation equations
// r(u, x) = 0 (Newton, warm-started from the last iterate with the first-order predictor
// u + V dx), and the objective is J(x) = M(u(x), x). Its gradient follows from the orbit's
// sensitivities V = du/dx = -r_u^{-1} r_x (one factorisation, one solve per parameter, the same
// linear solver as Newton), as the derivative of M along (V e_k, e_k) by central differences
// of the measures (as the continuation's extremum test does). The Hessian is Ipopt's
// limited-memory quasi-Newton approximation, which suits a handful of unknowns.
//
// Continuity: the optimiser follows the branch of orbits it starts on (every trial point is
// a Newton solve from the current orbit); on half a period (symmetric orbits) it cannot leave
// the symmetric set. A trial point where Newton fails counts as an evaluation error: Ipopt
// shortens its step. The mesh is fixed during one Ipopt solve; at its end the mesh error is
// estimated and, above the tolerance, NTST grows and the solve restarts from the optimum.
//
//   GaitOptimisationProblem problem;
//   problem.objective = "V_bar";  problem.variables = {{"omega", 0.1, 20}};
//   GaitOptimum best = optimise_gait(start_system, u, p, problem, {});
#pragma once

#include "core/collocation.hpp"
#include "core/floquet.hpp"
#include "core/orbit_observables.hpp"
#include "core/settings_rules.hpp"

#include <Eigen/Core>

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swimcont {

// The derived measure "efficiency": V_bar^2 / mean_input_power, Lighthill's efficiency divided
// by the towing drag coefficient of the straight swimmer (a constant of the model, so both have
// the same optimum). Needs a swimmer (V_bar) with an input_power observable.
inline constexpr const char* kEfficiency = "efficiency";
// The derived measure "max_multiplier": the largest Floquet multiplier modulus (the branch
// table's column). at_most {max_multiplier: 1} asks for a stable gait; minimised, it gives the
// most strongly attracting one. Smooth while the largest multiplier is simple (a real one or a
// complex pair); where two cross in modulus it has a kink.
inline constexpr const char* kMaxMultiplier = "max_multiplier";
// The value of a measure of OrbitMeasures by name, "efficiency" included; Error for an unknown name.
double gait_measure(const OrbitMeasures& measures, const std::string& name);
// The values of named measures of the orbit u of `system` at p, "efficiency" and
// "max_multiplier" included (the multipliers and the amplitudes computed only when asked for).
Eigen::VectorXd gait_measures(const CollocationSystem& system, const Eigen::VectorXd& u, const Eigen::VectorXd& p,
                              const std::vector<std::string>& names);
// True when gait_measures knows `name` for this model's orbits.
bool has_gait_measure(const Model& model, const std::string& name);

struct OptimisationVariable {
  std::string parameter;
  double lower = 0.0, upper = 0.0;
};

// lower <= measure <= upper at the optimum (either may be infinite).
struct MeasureConstraint {
  std::string measure;
  double lower = 0.0, upper = 0.0;
};

struct GaitOptimisationProblem {
  std::string objective = "V_bar";  // a measure (orbit_measure_names), "efficiency" or "max_multiplier"
  bool maximise = true;
  // Optimise the measure's magnitude: its sign at the start is kept (the optimiser does not
  // cross zero, where |M| is not differentiable).
  bool absolute = false;
  std::vector<OptimisationVariable> variables;
  std::vector<MeasureConstraint> constraints;
};

struct GaitOptimisationOptions {
  double tolerance = 1e-8;   // Ipopt's tol: KKT error of the objective scaled to 1 at the start
  int max_iterations = 200;  // Ipopt iterations per mesh
  NewtonOptions newton;      // the orbit at each trial point
  // Estimated relative mesh error (estimate_mesh_error) above which NTST grows after a solve
  // and the solve is repeated on the finer mesh; 0: the mesh stays.
  double mesh_tolerance = kDefaultMeshTolerance;
  int max_ntst = kDefaultMaxNtst;
  double stability_tolerance = 1e-9;  // |mu| <= 1 + this is stable
  // The optimality check after Ipopt returns (check_optimality, docs/theory.md 11): the largest
  // projected, scaled gradient of the Lagrangian and the constraint violation allowed at a point
  // called optimal, relative to the objective's and each constraint's size.
  double kkt_tolerance = 1e-5;
  // Ipopt solves restarted from a point that fails the check (fresh quasi-Newton memory), before
  // the run ends not optimal.
  int max_restarts = 2;
  const std::atomic<bool>* interrupt = nullptr;  // set by a signal handler: stop after this iteration
  // Called with every parameter vector at which the model is about to be evaluated (orbit
  // solves, measures, their difference quotients): for tests that the bounds are kept.
  std::function<void(const Eigen::VectorXd& parameters)> evaluation_observer;

  static std::span<const FieldRule<GaitOptimisationOptions>> field_rules();
  // The field rules and the Newton options' linear solver; optimise_gait refuses settings with
  // a violation (SettingsError).
  std::vector<SettingsViolation> validate() const;
};

// One Ipopt iteration, for progress lines and the history table.
struct OptimisationIterate {
  int iteration = 0;          // counted over every mesh
  int ntst = 0;
  Eigen::VectorXd variables;  // the iterate
  double objective = 0.0;     // the measure's value (signed, as gait_measure gives it)
  Eigen::VectorXd constraints;
  double dual_infeasibility = 0.0;    // Ipopt's inf_du (scaled)
  double primal_infeasibility = 0.0;  // inf_pr: the constraint violation
  int orbits_solved = 0;              // Newton solves so far
};
using OptimisationCallback = std::function<void(const OptimisationIterate&)>;

// How an optimisation ended. Only `optimal` is a checked optimum: Ipopt reported success AND
// the first-order (KKT) conditions hold at the returned point by check_optimality.
enum class OptimisationTermination {
  optimal,
  not_optimal,     // Ipopt reported success, but the point fails check_optimality (after restarts)
  max_iterations,  // Ipopt's iteration limit on a mesh
  interrupted,     // GaitOptimisationOptions::interrupt was set
  infeasible,      // Ipopt: the constraints cannot be met (locally infeasible)
  failed,          // any other stop of Ipopt (tiny step, restoration failure, ...)
};
// The summary's "status" text: "optimal", "not_optimal", "max_iterations", "interrupted",
// "infeasible", "failed".
const char* to_string(OptimisationTermination termination);

// The first-order optimality conditions at a point of the reduced problem, evaluated by our own
// gradients (not Ipopt's). Per variable the projected gradient of the Lagrangian
// G_k = dJ/dx_k + sum_i lambda_i dc_i/dx_k (J the minimised objective, sign included), in units
// of the objective's size per the variable's scale s_k: r_k = |G_k| s_k / size * min(1, dist_k / s_k),
// dist_k the distance to the bound that -G_k points at (infinite without one): a free variable
// needs G_k = 0, one on a bound only that G pushes outward. Per constraint the violation of
// its bounds and the complementarity of its multiplier, in units of its size.
struct OptimalityCheck {
  bool passed = false;
  double stationarity = 0.0;      // max_k r_k
  double feasibility = 0.0;       // max_i violation_i / size_i
  double complementarity = 0.0;   // max_i |lambda_i| min(distance to its pushed bound, size_i) / objective size
  double tolerance = 0.0;
  Eigen::VectorXd projected_gradient;  // r_k, per variable
  std::string reason;                  // why not passed ("" when passed)
};
struct OptimalityPoint {
  Eigen::VectorXd x, lower, upper;  // the variables and their bounds
  Eigen::VectorXd scales;           // s_k > 0: the variable's typical size
  Eigen::VectorXd gradient;         // dJ/dx of the minimised objective J
  double objective_size = 1.0;      // > 0
  Eigen::VectorXd constraints, constraint_lower, constraint_upper, constraint_sizes;
  Eigen::MatrixXd constraint_gradients;  // constraints x variables
  Eigen::VectorXd multipliers;           // Ipopt's lambda (Lagrangian J + lambda^T c)
};
OptimalityCheck check_optimality(const OptimalityPoint& point, double tolerance);

struct GaitOptimum {
  OptimisationTermination termination = OptimisationTermination::failed;
  std::string message;     // what happened, in words (for the log and the manifest)
  bool converged = false;  // termination == optimal
  OptimalityCheck optimality;  // the check at the returned point (the last round's)
  std::string ipopt_status;  // Ipopt's ApplicationReturnStatus / SolverReturn, for the record
  Eigen::VectorXd parameters;  // every parameter at the optimum
  Eigen::VectorXd variables;
  std::shared_ptr<const CollocationSystem> system;
  Eigen::VectorXd u;
  double objective = 0.0;
  Eigen::VectorXd gradient;      // d objective / d variables at the optimum
  Eigen::VectorXd constraint_values;
  std::vector<int> variables_at_bound;  // -1 at the lower bound, +1 at the upper, 0 free
  OrbitMeasures measures;
  FloquetMultipliers multipliers;
  bool stable = false;
  double mesh_error = 0.0;       // estimate_mesh_error(...).relative_error at the optimum
  int iterations = 0;
  int orbits_solved = 0;
  std::vector<OptimisationIterate> history;
};

// Optimises from the converged orbit u of `system` at `parameters` (every parameter; the
// variables' entries are the start). Throws Error for a problem that does not fit the model
// (unknown parameter or measure, a start outside the bounds, a start orbit that does not solve).
GaitOptimum optimise_gait(std::shared_ptr<const CollocationSystem> system, Eigen::VectorXd u, Eigen::VectorXd parameters,
                          const GaitOptimisationProblem& problem, const GaitOptimisationOptions& options,
                          const OptimisationCallback& callback = {});

// The objective J(x) and its gradient at the orbit of `system` near u (re-solved by Newton at
// x), as the optimiser computes them: for checks of the gradient against finite differences
// of J. Throws NumericalError if Newton fails.
struct ReducedObjective {
  double value = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd sensitivities;  // du/dx, one column per variable
};
ReducedObjective reduced_objective(const CollocationSystem& system, Eigen::VectorXd& u, const Eigen::VectorXd& parameters,
                                   const std::vector<int>& variables, const std::string& measure,
                                   const NewtonOptions& newton = {});

}  // namespace swimcont

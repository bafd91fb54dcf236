// Sweeps: many independent jobs over a grid of outer parameter values (docs/user-guide.md,
// "sweep"). The library part under `swimcont sweep`:
//   - the cells: each outer parameter's values (a list, or a linear/log range with a count),
//     combined as a grid (every combination, the last parameter fastest) or zipped;
//   - one cell's job with the outer values set (simulate, solve an orbit, continue, optimise),
//     its result typed (CellStatus, CellFailure) with the job's summary measures;
//   - the engine: a pool of worker threads, each with its own Model (the nlink model caches
//     per-shape factorisations, so an instance is never shared), results handed back to the
//     calling thread; optionally remote workers beside them (the MPI ranks, api/mpi/).
// A cell's result depends only on the cell, never on the worker or the order: the output of a
// sweep is the same for any number of threads or ranks.
#pragma once

#include <swimcont/swimcont.hpp>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swimcont {

// --- The cells ---------------------------------------------------------------------------------

enum class SweepScale { linear, log };

// count values from lower to upper, equally spaced (in the logarithm for log); count 1: lower.
// SettingsError (field "range") for an empty range: count < 1, lower >= upper with count > 1,
// a log range that is not positive, values that are not finite.
std::vector<double> sweep_range(double lower, double upper, long count, SweepScale scale);

struct OuterParameter {
  std::string name;
  std::vector<double> values;
};

enum class SweepCombination {
  grid,  // every combination; the first parameter slowest, the last fastest
  zip,   // the i-th value of every parameter together (all lists of one length)
};

// The number of cells (as a double: a grid of many parameters may exceed any integer).
double sweep_cell_count(const std::vector<OuterParameter>& outer, SweepCombination combination);

struct SweepCell {
  long index = 0;               // 0-based, the row of cells.csv
  std::vector<double> values;   // one per outer parameter, in their order
};

// Every cell, in order. SettingsError for no parameter, an empty value list, zip lists of
// different lengths.
std::vector<SweepCell> sweep_cells(const std::vector<OuterParameter>& outer, SweepCombination combination);

// --- One cell's job ----------------------------------------------------------------------------

enum class SweepJobKind { simulate, orbit, continuation, optimise };
const char* to_string(SweepJobKind kind);  // "simulate", "orbit", "continue", "optimise"

struct SweepJob {
  SweepJobKind kind = SweepJobKind::orbit;
  // simulate
  SimulationOptions simulation;
  Eigen::VectorXd initial_state;  // empty: zeros
  // orbit, continue, optimise: the start orbit (a simulated transient refined by Newton)
  OrbitSettings start;
  // continue: the diagram from the start (its parameter's start value is the model's)
  DiagramSettings diagram;
  // optimise
  GaitOptimisationProblem problem;
  GaitOptimisationOptions optimisation;
  // orbit, continue, optimise with warm starts: the transient of a warm start, from the
  // predecessor's orbit (few periods: it starts on a nearby orbit).
  int warm_transient_periods = 1;
};

enum class CellStatus { completed, failed };

// How a cell's start orbit was found (orbit, continue, optimise jobs).
enum class CellStart {
  cold,           // the job's own start: a transient from start.initial_state
  warm,           // from the predecessor's orbit (warm starts, below)
  cold_fallback,  // the warm start did not converge: the job's own start
};
const char* to_string(CellStart start);
std::optional<CellStart> parse_cell_start(std::string_view text);
const char* to_string(CellStatus status);

// Why a cell failed (CellStatus::failed), typed.
enum class CellFailure {
  none,
  start_not_converged,    // Newton on the collocation equations did not converge from the transient
  step_budget_exceeded,   // the integrator ran out of steps (transient or simulation)
  optimum_not_converged,  // the optimiser ended without an optimum (the last iterate's values are kept)
  model_error,            // the model could not be evaluated (ModelEvaluationError)
  numerical_error,        // a numerical failure (NumericalError)
  invalid_settings,       // the settings with these outer values are invalid (SettingsError)
  error,                  // any other error
};
const char* to_string(CellFailure failure);
std::optional<CellFailure> parse_cell_failure(std::string_view text);

struct CellResult {
  CellStatus status = CellStatus::failed;
  CellFailure failure = CellFailure::error;
  std::string message;                     // why, for a failure (or a note)
  std::vector<double> values;              // one per sweep_columns(); NaN where none
  std::vector<std::vector<double>> lists;  // one per sweep_list_columns() (e.g. every pitchfork's value)
  double seconds = 0.0;                    // wall time of the cell (not in cells.csv: not reproducible)
  CellStart start = CellStart::cold;
  std::vector<double> start_state;         // z(0) of the start orbit (empty: none): a successor's warm start
};

// The names of a job's summary measures on this model, in the order of CellResult::values:
//   simulate: converged, periods_run, map_change, then the last period's d, V_bar, theta_bar,
//             delta_theta, kappa (swimmers), mean_<state>, amplitude_<state>
//   orbit:    symmetric, norm, the orbit measures (orbit_measure_names), max_multiplier, stable
//   continue: branches, points, stopped_early, then the count of each special point type
//             (fold, pitchfork, period_doubling, torus, zero, extremum), curves (follow)
//   optimise: converged, objective, each variable, stable, max_multiplier, the orbit measures
std::vector<std::string> sweep_columns(const Model& model, const SweepJob& job);
// continue: <type>_<parameter> for fold, pitchfork, period_doubling, torus: the values of the
// free parameter at each (pitchforks of symmetric branches, not the ends of the branches that
// meet them), ascending. Other jobs: none.
std::vector<std::string> sweep_list_columns(const Model& model, const SweepJob& job);

// Runs one cell: the job with `parameters` (every model parameter, the outer values set). Never
// throws for a failure of the cell: it is the result's status and reason. warm: the start state
// of the cell's predecessor (warm starts; null or empty: the job's own start).
CellResult run_cell(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
                    const std::vector<double>* warm = nullptr);

// --- Warm starts -------------------------------------------------------------------------------
// A cell of an orbit, continue or optimise job may start from the orbit of one fixed neighbour,
// its predecessor: the previous cell along the last (fastest) outer parameter of a grid, the
// previous cell of a zip, when every outer value changes by at most max_step relative to the
// larger magnitude (|a - b| <= max_step max(|a|, |b|)). A cell waits for its predecessor, so a
// grid's rows are chains run one after the other, and different rows in parallel. Since the
// predecessor is fixed by the grid, never by which cell finished first, a cell's result is the
// same on any number of threads or ranks and after --resume (docs/user-guide.md, "sweep").
// -1 for a cell without one (the first of its row, or a step too large).
std::vector<long> warm_start_predecessors(const std::vector<SweepCell>& cells, const std::vector<OuterParameter>& outer,
                                          SweepCombination combination, double max_step);

// --- Running many cells ------------------------------------------------------------------------

// A cell's result as bytes (exact: doubles are copied bit for bit), to send to another process.
std::string serialise(const CellResult& result);
CellResult deserialise_cell_result(const std::string& bytes);  // Error for bytes that are not one

// Workers in other processes (the MPI ranks), polled by the thread that runs the sweep.
// A cell handed to a worker: its index and the warm start state (empty: none).
struct CellTask {
  long cell = -1;
  std::vector<double> warm;
};
// What a worker asking for work gets: a cell, nothing yet (every cell left waits for a running
// predecessor: ask again later), or nothing more (stop).
struct Handout {
  enum class Kind { run, wait, stop } kind = Kind::stop;
  CellTask task;
};

class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  // Serves what has arrived: a remote worker asking for work gets next_cell() (a wait: it is
  // served again at a later poll), a finished cell goes to done(index, result). Does not block
  // for long (about a millisecond).
  virtual void poll(const std::function<Handout()>& next_cell, const std::function<void(long, CellResult)>& done) = 0;
  // True when no remote worker runs a cell or will ask for one (all told to stop).
  virtual bool finished() const = 0;
};

struct SweepControl {
  // Once set, no cell is started; the running ones finish (docs/user-guide.md, "sweep").
  const std::atomic<bool>* stop = nullptr;
  // Each finished cell, on the calling thread, in the order they finish.
  std::function<void(long cell, const CellResult& result)> on_result;
  RemoteWorkers* remote = nullptr;
  // Warm starts: each cell's predecessor (warm_start_predecessors; empty: none), and the start
  // states of the cells finished before this run (--resume; empty: none).
  std::vector<long> predecessor;
  std::vector<std::vector<double>> finished_states;
};

// Runs the cells `pending` (indices into `cells`) on one thread per model in `models` (one Model
// per worker, none shared) and on control.remote, if any. parameters: every model parameter;
// outer[i] is the parameter index of the i-th outer parameter. Returns when every started cell
// has finished. A cell with a predecessor starts once it has finished, from its start state.
// Optimise cells run one at a time within a process (Ipopt 3.11 with MUMPS is not
// thread-safe); the other jobs in parallel.
void run_cells(const std::vector<const Model*>& models, const SweepJob& job, const Eigen::VectorXd& parameters,
               const std::vector<int>& outer, const std::vector<SweepCell>& cells, const std::vector<long>& pending,
               const SweepControl& control);

// The parameters of one cell: `parameters` with the outer values set.
Eigen::VectorXd cell_parameters(Eigen::VectorXd parameters, const std::vector<int>& outer, const SweepCell& cell);

}  // namespace swimcont

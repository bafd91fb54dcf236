// The sweep engine (api/sweep.hpp): cells, one cell's job, the worker threads.
#include "api/sweep.hpp"

#include "core/orbit_observables.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <thread>

namespace swimcont {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The special point types whose counts a continue cell reports, and those whose values it lists.
constexpr SpecialPointType kCountedTypes[] = {SpecialPointType::fold,   SpecialPointType::pitchfork,
                                              SpecialPointType::period_doubling, SpecialPointType::torus,
                                              SpecialPointType::zero,   SpecialPointType::extremum};
constexpr SpecialPointType kListedTypes[] = {SpecialPointType::fold, SpecialPointType::pitchfork,
                                             SpecialPointType::period_doubling, SpecialPointType::torus};

std::vector<std::string> measure_columns(const Model& model) { return orbit_measure_names(model); }

void add_measures(std::vector<double>& values, const Model& model, const OrbitMeasures& m) {
  for (const auto& name : measure_columns(model)) values.push_back(m.has(name) ? m.get(name) : kNaN);
}

}  // namespace

const char* to_string(SweepJobKind kind) {
  switch (kind) {
    case SweepJobKind::simulate: return "simulate";
    case SweepJobKind::orbit: return "orbit";
    case SweepJobKind::continuation: return "continue";
    case SweepJobKind::optimise: return "optimise";
  }
  return "unknown";
}

const char* to_string(CellStatus status) { return status == CellStatus::completed ? "completed" : "failed"; }

const char* to_string(CellFailure failure) {
  switch (failure) {
    case CellFailure::none: return "none";
    case CellFailure::start_not_converged: return "start_not_converged";
    case CellFailure::step_budget_exceeded: return "step_budget_exceeded";
    case CellFailure::optimum_not_converged: return "optimum_not_converged";
    case CellFailure::model_error: return "model_error";
    case CellFailure::numerical_error: return "numerical_error";
    case CellFailure::invalid_settings: return "invalid_settings";
    case CellFailure::error: return "error";
  }
  return "error";
}

const char* to_string(CellStart start) {
  switch (start) {
    case CellStart::cold: return "cold";
    case CellStart::warm: return "warm";
    case CellStart::cold_fallback: return "cold_fallback";
  }
  return "cold";
}

std::optional<CellStart> parse_cell_start(std::string_view text) {
  for (CellStart s : {CellStart::cold, CellStart::warm, CellStart::cold_fallback})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

std::optional<CellFailure> parse_cell_failure(std::string_view text) {
  for (CellFailure f : {CellFailure::none, CellFailure::start_not_converged, CellFailure::step_budget_exceeded,
                        CellFailure::optimum_not_converged, CellFailure::model_error, CellFailure::numerical_error,
                        CellFailure::invalid_settings, CellFailure::error})
    if (text == to_string(f)) return f;
  return std::nullopt;
}

// --- Cells ---------------------------------------------------------------------------------------

std::vector<double> sweep_range(double lower, double upper, long count, SweepScale scale) {
  if (count < 1) throw SettingsError("range", "needs a count of at least 1, got " + std::to_string(count));
  if (!std::isfinite(lower) || !std::isfinite(upper)) throw SettingsError("range", "must be finite");
  if (count > 1 && !(lower < upper)) throw SettingsError("range", "is empty: lower must be below upper");
  if (scale == SweepScale::log && !(lower > 0)) throw SettingsError("range", "a log range must be positive");
  std::vector<double> out;
  out.reserve(static_cast<size_t>(count));
  for (long i = 0; i < count; ++i) {
    // The ends exactly as given; the points between by the same formula on every machine.
    if (i == 0) {
      out.push_back(lower);
    } else if (i == count - 1) {
      out.push_back(upper);
    } else {
      // Multiplied before divided, and in decades: [1e-3, 1, 7] gives 0.01 exactly.
      const double i_ = static_cast<double>(i), n = static_cast<double>(count - 1);
      out.push_back(scale == SweepScale::log
                        ? std::pow(10.0, std::log10(lower) + i_ * (std::log10(upper) - std::log10(lower)) / n)
                        : lower + i_ * (upper - lower) / n);
    }
  }
  return out;
}

double sweep_cell_count(const std::vector<OuterParameter>& outer, SweepCombination combination) {
  if (outer.empty()) return 0;
  if (combination == SweepCombination::zip) return static_cast<double>(outer.front().values.size());
  double n = 1;
  for (const auto& p : outer) n *= static_cast<double>(p.values.size());
  return n;
}

std::vector<SweepCell> sweep_cells(const std::vector<OuterParameter>& outer, SweepCombination combination) {
  if (outer.empty()) throw SettingsError("parameters", "names no outer parameter");
  for (const auto& p : outer)
    if (p.values.empty()) throw SettingsError(p.name, "has no values");
  std::vector<SweepCell> cells;
  if (combination == SweepCombination::zip) {
    for (const auto& p : outer)
      if (p.values.size() != outer.front().values.size())
        throw SettingsError(p.name, "has " + std::to_string(p.values.size()) + " values, but " + outer.front().name +
                                        " has " + std::to_string(outer.front().values.size()) +
                                        " (zip pairs the i-th values: the lists must have one length)");
    for (size_t i = 0; i < outer.front().values.size(); ++i) {
      SweepCell c;
      c.index = static_cast<long>(i);
      for (const auto& p : outer) c.values.push_back(p.values[i]);
      cells.push_back(std::move(c));
    }
    return cells;
  }
  const long total = static_cast<long>(sweep_cell_count(outer, combination));
  cells.reserve(static_cast<size_t>(total));
  std::vector<size_t> at(outer.size(), 0);  // an odometer, the last parameter fastest
  for (long k = 0; k < total; ++k) {
    SweepCell c;
    c.index = k;
    for (size_t i = 0; i < outer.size(); ++i) c.values.push_back(outer[i].values[at[i]]);
    cells.push_back(std::move(c));
    for (size_t i = outer.size(); i-- > 0;) {
      if (++at[i] < outer[i].values.size()) break;
      at[i] = 0;
    }
  }
  return cells;
}

Eigen::VectorXd cell_parameters(Eigen::VectorXd parameters, const std::vector<int>& outer, const SweepCell& cell) {
  for (size_t i = 0; i < outer.size(); ++i) parameters[outer[i]] = cell.values[i];
  return parameters;
}

std::vector<long> warm_start_predecessors(const std::vector<SweepCell>& cells, const std::vector<OuterParameter>& outer,
                                          SweepCombination combination, double max_step) {
  std::vector<long> predecessor(cells.size(), -1);
  if (outer.empty()) return predecessor;
  auto near = [&](double a, double b) { return std::abs(a - b) <= max_step * std::max(std::abs(a), std::abs(b)); };
  const size_t last = outer.size() - 1, row = outer.back().values.size();
  for (size_t k = 1; k < cells.size(); ++k) {
    // A grid's row: the cells of one value of every parameter but the last (the fastest).
    if (combination == SweepCombination::grid && k % row == 0) continue;
    bool small = true;
    for (size_t i = 0; i <= last; ++i) small = small && near(cells[k].values[i], cells[k - 1].values[i]);
    if (small) predecessor[k] = static_cast<long>(k - 1);
  }
  return predecessor;
}

// --- Columns -------------------------------------------------------------------------------------

std::vector<std::string> sweep_columns(const Model& model, const SweepJob& job) {
  std::vector<std::string> c;
  switch (job.kind) {
    case SweepJobKind::simulate:
      c = {"converged", "periods_run", "map_change"};
      if (has_planar_body_velocity(model))
        for (const char* n : {"d", "V_bar", "theta_bar", "delta_theta", "kappa"}) c.emplace_back(n);
      for (const auto& s : model.state_names()) c.push_back("mean_" + s);
      for (const auto& s : model.state_names()) c.push_back("amplitude_" + s);
      break;
    case SweepJobKind::orbit:
      c = {"symmetric", "norm", "ntst", "mesh_error"};
      for (const auto& n : measure_columns(model)) c.push_back(n);
      c.emplace_back("max_multiplier");
      c.emplace_back("stable");
      break;
    case SweepJobKind::continuation:
      c = {"branches", "points", "stopped_early"};
      for (const char* n : {"folds", "pitchforks", "period_doublings", "tori", "zeros", "extrema"}) c.emplace_back(n);
      if (job.diagram.follow) c.emplace_back("curves");
      break;
    case SweepJobKind::optimise:
      c = {"converged", "objective"};
      for (const auto& v : job.problem.variables) c.push_back(v.parameter);
      c.emplace_back("stable");
      c.emplace_back("max_multiplier");
      for (const auto& n : measure_columns(model)) c.push_back(n);
      break;
  }
  return c;
}

std::vector<std::string> sweep_list_columns(const Model& model, const SweepJob& job) {
  std::vector<std::string> c;
  if (job.kind == SweepJobKind::continuation)
    for (SpecialPointType t : kListedTypes) c.push_back(std::string(to_string(t)) + "_" + job.diagram.continuation.parameter);
  return c;
}

// --- One cell ------------------------------------------------------------------------------------

namespace {

std::mutex& optimiser_mutex() {
  static std::mutex m;
  return m;
}

// The start orbit of a cell, or the failure why not. From the predecessor's start state when
// given (warm), else, or when that does not converge, the job's own start.
std::optional<Orbit> start_of(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
                              const std::vector<double>* warm, CellResult& r) {
  auto found = [&](const Orbit& orbit, CellStart how) {
    r.start = how;
    const Eigen::VectorXd z0 = orbit.system->evaluate(orbit.u, 0.0);
    r.start_state.assign(z0.data(), z0.data() + z0.size());
    return orbit;
  };
  r.start = CellStart::cold;
  if (warm && !warm->empty()) {
    OrbitSettings settings = job.start;
    settings.initial_state = Eigen::Map<const Eigen::VectorXd>(warm->data(), static_cast<Eigen::Index>(warm->size()));
    settings.transient_periods = job.warm_transient_periods;
    try {
      const OrbitSolution s = solve_orbit(model, parameters, settings);
      if (s.converged()) return found(s.orbit, CellStart::warm);
    } catch (const Error&) {  // the model failed from the warm start: the cell's own start decides
    }
    r.start = CellStart::cold_fallback;
  }
  const OrbitSolution s = solve_orbit(model, parameters, job.start);
  if (s.converged()) return found(s.orbit, r.start);
  r.status = CellStatus::failed;
  r.failure = s.status == OrbitStatus::step_budget_exceeded ? CellFailure::step_budget_exceeded
                                                            : CellFailure::start_not_converged;
  r.message = s.message;
  return std::nullopt;
}

void run_simulate(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job, CellResult& r) {
  SimulationOptions options = job.simulation;
  options.keep_all_periods = false;
  const Eigen::VectorXd z0 =
      job.initial_state.size() ? job.initial_state : Eigen::VectorXd::Zero(model.state_dimension());
  const SimulationResult s = simulate(model, parameters, z0, options);
  const PeriodRecord& last = s.periods.back();
  r.values = {s.converged ? 1.0 : 0.0, static_cast<double>(last.index), last.map_change};
  if (has_planar_body_velocity(model))
    for (double v : {last.d, last.V_bar, last.theta_bar, last.delta_theta, last.kappa}) r.values.push_back(v);
  for (Eigen::Index i = 0; i < last.state_mean.size(); ++i) r.values.push_back(last.state_mean[i]);
  for (Eigen::Index i = 0; i < last.state_amplitude.size(); ++i) r.values.push_back(last.state_amplitude[i]);
  r.status = CellStatus::completed;
  r.failure = CellFailure::none;
  if (!s.converged && options.until_converged)
    r.message = "not converged within " + std::to_string(last.index) + " periods";
}

void run_orbit(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
               const std::vector<double>* warm, CellResult& r) {
  const std::optional<Orbit> orbit = start_of(model, parameters, job, warm, r);
  if (!orbit) return;
  const OrbitMeasures m = measures_of(*orbit);
  const FloquetMultipliers mu = multipliers_of(*orbit);
  r.values = {orbit->system->symmetry() == OrbitSymmetry::half_period ? 1.0 : 0.0, orbit_norm(*orbit->system, orbit->u),
              static_cast<double>(orbit->system->mesh().ntst()),
              estimate_mesh_error(*orbit->system, orbit->u).relative_error};
  add_measures(r.values, model, m);
  r.values.push_back(mu.largest_modulus());
  r.values.push_back(mu.stable(ContinuationSettings{}.stability_tolerance) ? 1.0 : 0.0);
  r.status = CellStatus::completed;
  r.failure = CellFailure::none;
}

void run_continue(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
                  const std::vector<double>* warm, CellResult& r) {
  const std::optional<Orbit> start = start_of(model, parameters, job, warm, r);
  if (!start) return;
  const Diagram d = continue_diagram(model, *start, job.diagram);
  const int free = model.parameter_index(job.diagram.continuation.parameter);
  double points = 0, early = 0;
  for (const Branch& b : d.branches) {
    points += static_cast<double>(b.points.size());
    if (!is_regular_end(b.stop)) ++early;
  }
  r.values = {static_cast<double>(d.branches.size()), points, early};
  // A pitchfork is counted once: where an asymmetric branch ends on the symmetric one is the
  // same bifurcation seen from the other side.
  auto counted = [](const SpecialPoint* p) { return !p->meets_symmetric_branch; };
  for (SpecialPointType t : kCountedTypes) {
    const auto points_of_type = d.special_points(t);
    r.values.push_back(static_cast<double>(std::count_if(points_of_type.begin(), points_of_type.end(), counted)));
  }
  if (job.diagram.follow) r.values.push_back(static_cast<double>(d.curves.size()));
  for (SpecialPointType t : kListedTypes) {
    std::vector<double> at;
    for (const SpecialPoint* p : d.special_points(t))
      if (counted(p)) at.push_back(p->point.p[free]);
    std::sort(at.begin(), at.end());
    r.lists.push_back(std::move(at));
  }
  r.status = CellStatus::completed;
  r.failure = CellFailure::none;
  if (early > 0) {
    for (const Branch& b : d.branches)
      if (!is_regular_end(b.stop)) {
        r.message = "branch " + std::to_string(b.id) + " stopped early: " + b.stop_message;
        break;
      }
  }
}

void run_optimise(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
                  const std::vector<double>* warm, CellResult& r) {
  const std::optional<Orbit> start = start_of(model, parameters, job, warm, r);
  if (!start) return;
  GaitOptimum best;
  {
    const std::lock_guard<std::mutex> lock(optimiser_mutex());  // Ipopt 3.11 + MUMPS: one at a time
    best = optimise(*start, job.problem, job.optimisation);
  }
  r.values = {best.converged ? 1.0 : 0.0, best.objective};
  for (Eigen::Index i = 0; i < best.variables.size(); ++i) r.values.push_back(best.variables[i]);
  r.values.push_back(best.stable ? 1.0 : 0.0);
  r.values.push_back(best.multipliers.largest_modulus());
  add_measures(r.values, model, best.measures);
  if (best.converged) {
    r.status = CellStatus::completed;
    r.failure = CellFailure::none;
  } else {
    r.status = CellStatus::failed;
    r.failure = CellFailure::optimum_not_converged;
    r.message = std::string(to_string(best.termination)) + ": " + best.message;
  }
}

}  // namespace

CellResult run_cell(const Model& model, const Eigen::VectorXd& parameters, const SweepJob& job,
                    const std::vector<double>* warm) {
  CellResult r;
  const auto started = std::chrono::steady_clock::now();
  // A failure keeps how the start was found (and its state: the successor's warm start).
  auto fail = [&r](CellFailure failure, const char* what) {
    r.status = CellStatus::failed;
    r.failure = failure;
    r.message = what;
    r.values.clear();
    r.lists.clear();
  };
  try {
    switch (job.kind) {
      case SweepJobKind::simulate: run_simulate(model, parameters, job, r); break;
      case SweepJobKind::orbit: run_orbit(model, parameters, job, warm, r); break;
      case SweepJobKind::continuation: run_continue(model, parameters, job, warm, r); break;
      case SweepJobKind::optimise: run_optimise(model, parameters, job, warm, r); break;
    }
  } catch (const StepBudgetExceeded& e) {
    fail(CellFailure::step_budget_exceeded, e.what());
  } catch (const ModelEvaluationError& e) {
    fail(CellFailure::model_error, e.what());
  } catch (const NumericalError& e) {
    fail(CellFailure::numerical_error, e.what());
  } catch (const SettingsError& e) {
    fail(CellFailure::invalid_settings, e.what());
  } catch (const std::exception& e) {
    fail(CellFailure::error, e.what());
  }
  // Every row has every column: what a failed cell has not computed is NaN.
  const size_t columns = sweep_columns(model, job).size(), lists = sweep_list_columns(model, job).size();
  r.values.resize(columns, kNaN);
  r.lists.resize(lists);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

// --- Bytes ---------------------------------------------------------------------------------------

namespace {

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <typename T>
T take(const std::string& in, size_t& at) {
  if (at + sizeof(T) > in.size()) throw Error("a cell result's bytes end early");
  T v;
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

}  // namespace

std::string serialise(const CellResult& r) {
  std::string out;
  put<int32_t>(out, static_cast<int32_t>(r.status));
  put<int32_t>(out, static_cast<int32_t>(r.failure));
  put<uint64_t>(out, r.message.size());
  out += r.message;
  put<uint64_t>(out, r.values.size());
  for (double v : r.values) put(out, v);
  put<uint64_t>(out, r.lists.size());
  for (const auto& l : r.lists) {
    put<uint64_t>(out, l.size());
    for (double v : l) put(out, v);
  }
  put(out, r.seconds);
  put<int32_t>(out, static_cast<int32_t>(r.start));
  put<uint64_t>(out, r.start_state.size());
  for (double v : r.start_state) put(out, v);
  return out;
}

CellResult deserialise_cell_result(const std::string& in) {
  size_t at = 0;
  CellResult r;
  const auto status = take<int32_t>(in, at), failure = take<int32_t>(in, at);
  if (status < 0 || status > 1 || failure < 0 || failure > static_cast<int32_t>(CellFailure::error))
    throw Error("a cell result's bytes hold an unknown status");
  r.status = static_cast<CellStatus>(status);
  r.failure = static_cast<CellFailure>(failure);
  const auto length = take<uint64_t>(in, at);
  if (at + length > in.size()) throw Error("a cell result's bytes end early");
  r.message = in.substr(at, length);
  at += length;
  const auto n = take<uint64_t>(in, at);
  if (n > in.size()) throw Error("a cell result's bytes end early");
  for (uint64_t i = 0; i < n; ++i) r.values.push_back(take<double>(in, at));
  const auto lists = take<uint64_t>(in, at);
  if (lists > in.size()) throw Error("a cell result's bytes end early");
  for (uint64_t k = 0; k < lists; ++k) {
    const auto m = take<uint64_t>(in, at);
    if (m > in.size()) throw Error("a cell result's bytes end early");
    std::vector<double> l;
    for (uint64_t i = 0; i < m; ++i) l.push_back(take<double>(in, at));
    r.lists.push_back(std::move(l));
  }
  r.seconds = take<double>(in, at);
  const auto start = take<int32_t>(in, at);
  if (start < 0 || start > static_cast<int32_t>(CellStart::cold_fallback)) throw Error("a cell result's bytes hold an unknown start");
  r.start = static_cast<CellStart>(start);
  const auto states = take<uint64_t>(in, at);
  if (states > in.size()) throw Error("a cell result's bytes end early");
  for (uint64_t i = 0; i < states; ++i) r.start_state.push_back(take<double>(in, at));
  if (at != in.size()) throw Error("a cell result's bytes go on after its end");
  return r;
}

// --- The pool ------------------------------------------------------------------------------------

void run_cells(const std::vector<const Model*>& models, const SweepJob& job, const Eigen::VectorXd& parameters,
               const std::vector<int>& outer, const std::vector<SweepCell>& cells, const std::vector<long>& pending,
               const SweepControl& control) {
  std::mutex mutex;
  std::condition_variable finished_one, ready_one;  // to the calling thread; to waiting workers
  std::deque<std::pair<long, CellResult>> done;
  size_t running_threads = models.size();

  // Per cell: in this run's pending list and not yet handed out; finished in this run (then its
  // start state is in states); states of the cells finished before (control.finished_states).
  const size_t n = cells.size();
  std::vector<char> in_run(n, 0), waiting(n, 0), finished(n, 0);
  for (long k : pending) in_run[static_cast<size_t>(k)] = waiting[static_cast<size_t>(k)] = 1;
  std::vector<std::vector<double>> states(n);
  size_t first = 0;  // into pending: every cell before it is handed out
  auto predecessor = [&](long k) { return control.predecessor.empty() ? -1L : control.predecessor[static_cast<size_t>(k)]; };
  auto stopping = [&] { return control.stop && control.stop->load(); };

  // Under the mutex: the first pending cell whose predecessor has finished (deterministic: what a
  // cell computes depends on its predecessor only, never on this order).
  auto take_next = [&]() -> Handout {
    if (stopping()) return {};
    while (first < pending.size() && !waiting[static_cast<size_t>(pending[first])]) ++first;
    if (first >= pending.size()) return {};
    for (size_t i = first; i < pending.size(); ++i) {
      const long k = pending[i];
      if (!waiting[static_cast<size_t>(k)]) continue;
      const long p = predecessor(k);
      const bool before = p >= 0 && !in_run[static_cast<size_t>(p)];
      if (p >= 0 && !finished[static_cast<size_t>(p)] && !before) continue;  // its predecessor runs
      waiting[static_cast<size_t>(k)] = 0;
      Handout h{Handout::Kind::run, {k, {}}};
      if (p >= 0)
        h.task.warm = before ? (static_cast<size_t>(p) < control.finished_states.size() ? control.finished_states[static_cast<size_t>(p)]
                                                                                        : std::vector<double>{})
                             : states[static_cast<size_t>(p)];
      return h;
    }
    return {Handout::Kind::wait, {}};
  };
  // Under the mutex: a cell has finished (its successor may start).
  auto record = [&](long k, const CellResult& r) {
    finished[static_cast<size_t>(k)] = 1;
    states[static_cast<size_t>(k)] = r.start_state;
  };

  std::vector<std::thread> threads;
  for (const Model* model : models)
    threads.emplace_back([&, model] {
      for (;;) {
        Handout h;
        {
          std::unique_lock<std::mutex> lock(mutex);
          while ((h = take_next()).kind == Handout::Kind::wait) ready_one.wait_for(lock, std::chrono::milliseconds(100));
        }
        if (h.kind == Handout::Kind::stop) break;
        const long k = h.task.cell;
        const SweepCell& cell = cells[static_cast<size_t>(k)];
        CellResult r = run_cell(*model, cell_parameters(parameters, outer, cell), job, &h.task.warm);
        {
          const std::lock_guard<std::mutex> lock(mutex);
          record(k, r);
          done.emplace_back(k, std::move(r));
        }
        finished_one.notify_one();
        ready_one.notify_all();
      }
      {
        const std::lock_guard<std::mutex> lock(mutex);
        --running_threads;
      }
      finished_one.notify_one();
    });

  // The calling thread: hands finished cells to on_result and serves the remote workers.
  for (;;) {
    std::deque<std::pair<long, CellResult>> batch;
    bool threads_done = false;
    {
      std::unique_lock<std::mutex> lock(mutex);
      const auto wait = control.remote ? std::chrono::milliseconds(1) : std::chrono::milliseconds(200);
      finished_one.wait_for(lock, wait, [&] { return !done.empty() || running_threads == 0; });
      batch.swap(done);
      threads_done = running_threads == 0;
    }
    for (auto& [k, r] : batch)
      if (control.on_result) control.on_result(k, r);
    if (control.remote)
      control.remote->poll(
          [&]() -> Handout {
            const std::lock_guard<std::mutex> lock(mutex);
            return take_next();
          },
          [&](long k, CellResult r) {
            {
              const std::lock_guard<std::mutex> lock(mutex);
              record(k, r);
            }
            ready_one.notify_all();
            if (control.on_result) control.on_result(k, r);
          });
    if (threads_done && (!control.remote || control.remote->finished())) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (done.empty()) break;
    }
  }
  for (auto& t : threads) t.join();
}

}  // namespace swimcont

#include "apps/sweep_command.hpp"

#include "apps/continue_command.hpp"
#include "apps/interrupt.hpp"
#include "apps/model_config.hpp"
#include "apps/optimise_command.hpp"
#include "apps/progress_bar.hpp"
#include "apps/run_output.hpp"
#include "apps/run_session.hpp"
#include "apps/simulate_command.hpp"
#include "apps/start_orbit_config.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <thread>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

using json = nlohmann::ordered_json;

// A grid larger than this is refused even with --force: its cell list alone would take gigabytes.
constexpr double kMaxCellsEver = 1e7;

SweepDistribution* g_distribution = nullptr;

const char* const kJobSections[] = {"simulate", "orbit", "continue", "optimise"};

std::string joined(const std::vector<std::string>& names, const std::string& separator = ", ") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

// --- Tables --------------------------------------------------------------------------------------

std::shared_ptr<const OptionTable> orbit_section_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>(
        "orbit", "one periodic orbit per cell: a simulated transient refined by Newton on the collocation equations, "
                 "its measures and Floquet multipliers");
    t->add(table_option("start", start_section_table()));
    t->add(table_option("mesh", mesh_section_table(false)));
    return t;
  }();
  return table;
}

}  // namespace

std::shared_ptr<const OptionTable> sweep_section_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>(
        "sweep", "the outer parameters (each cell of their grid is one job with their values set) and the job");
    t->add(string_option("job", "the job run in every cell, with its own section of this file")
               .is_required()
               .one_of({"simulate", "orbit", "continue", "optimise"}));
    t->add(map_option("values", OptionType::real_list, "outer parameters given by their values, e.g. {A_1: [0.5, 1]}")
               .with_default("{}"));
    t->add(map_option("linear", OptionType::real_list,
                      "outer parameters given as [lower, upper, count], equally spaced, e.g. {omega: [0.5, 2, 4]}")
               .with_default("{}"));
    t->add(map_option("log", OptionType::real_list,
                      "outer parameters given as [lower, upper, count], equally spaced in the logarithm, e.g. {k_1: [1e-3, 1, 4]}")
               .with_default("{}"));
    t->add(string_option("combine", "grid: every combination (the first parameter in the file slowest); zip: the "
                                    "i-th values together")
               .with_default("grid")
               .one_of({"grid", "zip"}));
    t->add(integer_option("max_cells", "more cells than this are refused without --force (the message gives the count "
                                       "and the time estimated from one cell)")
               .with_default("10000")
               .at_least(1));
    t->add(boolean_option("warm_start", "orbit, continue, optimise: a cell starts from the orbit of its predecessor (the "
                                        "previous cell along the last outer parameter) when the step is small; the "
                                        "table is the same for any --jobs, ranks or --resume")
               .with_default("false"));
    t->add(real_option("warm_start_max_step", "a warm start needs every outer value within this fraction of the larger "
                                              "magnitude of the predecessor's: |a - b| <= step max(|a|, |b|)")
               .with_default("0.5")
               .greater_than(0));
    t->add(integer_option("warm_start_transient_periods", "periods simulated from the predecessor's orbit before Newton")
               .with_default("1")
               .at_least(0));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> sweep_config_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>("", "swimcont sweep: the model, the sweep, its job's section and the output folder");
    t->add(table_option("model", model_section_table()).is_required());
    t->add(table_option("sweep", sweep_section_table()).is_required());
    t->add(table_option("simulate", simulate_section_table()));
    t->add(table_option("orbit", orbit_section_table()));
    t->add(table_option("continue", continue_section_table()));
    t->add(table_option("optimise", optimise_section_table()));
    t->add(string_option("output", "output folder (relative to the current directory); --output overrides").is_required());
    return t;
  }();
  return table;
}

void set_sweep_distribution(SweepDistribution* distribution) { g_distribution = distribution; }

namespace {

// --- Reading the file ----------------------------------------------------------------------------

struct SweepPlan {
  SweepJob job;
  std::vector<OuterParameter> outer;
  std::vector<int> outer_index;
  SweepCombination combination = SweepCombination::grid;
  double cell_count = 0;
  std::vector<std::string> columns, lists;
  bool warm_start = false;
  double warm_start_max_step = 0.5;
  long max_cells = 0;
};

// The job named in the raw file (before validation): the other jobs' sections need not satisfy
// their required keys. Empty when the file does not say (validation then reports it).
std::string job_of(const ConfigDocument& doc) {
  try {
    const YAML::Node& root = doc.root;
    if (root.IsMap() && root["sweep"] && root["sweep"].IsMap() && root["sweep"]["job"] && root["sweep"]["job"].IsScalar())
      return root["sweep"]["job"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "";
}

OrbitSettings orbit_settings(const ConfigSection& start, const ConfigSection& mesh) {
  if (start.given("run")) start.fail("run", "a sweep's cells start from a simulation (start.run and start.label are not supported)");
  if (start.given("label")) start.fail("label", "a sweep's cells start from a simulation (start.run and start.label are not supported)");
  OrbitSettings s;
  if (start.given("initial_state")) {
    const auto v = start.real_list("initial_state");
    s.initial_state = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  const std::string symmetric = start.string("symmetric");
  s.symmetry = symmetric == "true"    ? OrbitSymmetryChoice::symmetric
               : symmetric == "false" ? OrbitSymmetryChoice::full
                                      : OrbitSymmetryChoice::automatic;
  s.ntst = static_cast<int>(std::min<int64_t>(mesh.integer("ntst"), 1 << 20));
  s.ncol = static_cast<int>(mesh.integer("ncol"));
  s.mesh_tolerance = mesh.real("tolerance");
  s.max_ntst = static_cast<int>(std::min<long long>(max_ntst_of(mesh), 1 << 20));
  s.transient_periods = static_cast<int>(start.integer("transient_periods"));
  s.integrator = integrator_options(start.section("integrator"));
  return s;
}

void check_initial_state(const ConfigSection& section, const Model& model) {
  if (!section.given("initial_state")) return;
  const auto v = section.real_list("initial_state");
  if (static_cast<int>(v.size()) != model.state_dimension())
    section.fail("initial_state", "has " + std::to_string(v.size()) + " entries, but model '" + model.name() + "' has " +
                                      std::to_string(model.state_dimension()) + " states (" +
                                      joined(model.state_names()) + ")");
}

// The outer parameters, in the order of the file, each checked against the model at its key.
void read_outer_parameters(const ConfigSection& sweep, const Model& model, SweepPlan& plan) {
  std::vector<std::string> names;
  for (const auto& p : model.parameters()) names.push_back(p.name);
  struct Entry {
    std::string map;
    ConfigSection::MapEntry entry;
  };
  std::vector<Entry> entries;
  for (const char* map : {"values", "linear", "log"})
    for (auto& e : sweep.map_entries(map)) entries.push_back({map, e});
  // Sorted by index: assigning a YAML::Node (as std::sort would) writes into the document.
  std::vector<size_t> order(entries.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const YAML::Mark &x = entries[a].entry.key_mark, &y = entries[b].entry.key_mark;
    return std::pair(x.line, x.column) < std::pair(y.line, y.column);
  });
  if (entries.empty())
    sweep.fail("values", "names no outer parameter: give at least one in values, linear or log, like linear: {omega: [0.5, 2, 4]}");
  std::set<std::string> seen;
  for (size_t i : order) {
    const std::string& map = entries[i].map;
    const ConfigSection::MapEntry& e = entries[i].entry;
    const std::string path = sweep.key_path(map) + "." + e.key;
    const auto it = std::find(names.begin(), names.end(), e.key);
    if (it == names.end())
      sweep.fail_at(e.key_mark, path, "model '" + model.name() + "' has no parameter '" + e.key + "'" +
                                          did_you_mean(e.key, names, " (it has: " + joined(names) + ")"));
    if (!seen.insert(e.key).second) sweep.fail_at(e.key_mark, path, "is an outer parameter twice");
    std::vector<double> given;
    for (const auto& x : e.value) given.push_back(real_of(x));
    OuterParameter p{e.key, {}};
    if (map == "values") {
      if (given.empty()) sweep.fail_at(e.value.Mark(), path, "is an empty list: give at least one value");
      p.values = given;
    } else {
      if (given.size() != 3 || given[2] != std::floor(given[2]))
        sweep.fail_at(e.value.Mark(), path, "expected [lower, upper, count] with an integer count");
      if (given[2] > kMaxCellsEver) sweep.fail_at(e.value.Mark(), path, "count " + short_number(given[2]) + " is too large");
      try {
        p.values = sweep_range(given[0], given[1], static_cast<long>(given[2]), map == "log" ? SweepScale::log : SweepScale::linear);
      } catch (const SettingsError& err) {
        sweep.fail_at(e.value.Mark(), path, err.violations().front().problem);
      }
    }
    const ParameterInfo& info = model.parameters()[static_cast<size_t>(it - names.begin())];
    for (double v : p.values)
      if (!info.admits(v))
        sweep.fail_at(e.value.Mark(), path, short_number(v) + " is outside the admissible range " + info.range_text() +
                                                " of '" + info.name + "' (" + info.doc + ")");
    if (static_cast<int>(it - names.begin()) == model.frequency_parameter())
      for (double v : p.values)
        if (!(v > 0 && std::isfinite(v)))
          sweep.fail_at(e.value.Mark(), path, "the forcing frequency must be positive and finite, got " + short_number(v));
    plan.outer_index.push_back(static_cast<int>(it - names.begin()));
    plan.outer.push_back(std::move(p));
  }
}

// The job's settings: the readers of the commands themselves, so a key means the same here; an
// outer parameter the job varies itself is refused.
SweepJob read_job(const PreparedRun& run, const std::string& job, const SweepPlan& plan) {
  const Model& model = *run.model.model;
  SweepJob j;
  auto refuse_outer = [&](const std::string& name, const ConfigSection& at, const std::string& key, const std::string& why) {
    for (const auto& p : plan.outer)
      if (p.name == name) at.fail(key, "'" + name + "' is an outer parameter of the sweep; " + why);
  };
  if (job == "simulate") {
    j.kind = SweepJobKind::simulate;
    const ConfigSection sim = run.root.section("simulate");
    SimulationSection section = read_simulation_section(sim, model);
    if (sim.given("initial_state")) j.initial_state = std::move(section.initial_state);  // empty: zeros
    j.simulation = section.options;
  } else if (job == "orbit") {
    j.kind = SweepJobKind::orbit;
    const ConfigSection orbit = run.root.section("orbit");
    check_initial_state(orbit.section("start"), model);
    j.start = orbit_settings(orbit.section("start"), orbit.section("mesh"));
  } else if (job == "continue") {
    j.kind = SweepJobKind::continuation;
    const ConfigSection cont = run.root.section("continue");
    check_initial_state(cont.section("start"), model);
    j.start = orbit_settings(cont.section("start"), cont.section("mesh"));
    j.diagram = continue_diagram_settings(run);
    refuse_outer(j.diagram.continuation.parameter, cont, "parameter", "the continuation needs a parameter of its own");
    if (j.diagram.follow)
      refuse_outer(j.diagram.follow->second, cont.section("follow"), "parameter",
                   "the pitchfork curves need a second parameter of their own");
    const double value = run.model.parameters[model.parameter_index(j.diagram.continuation.parameter)];
    if (!(value >= j.diagram.continuation.lower && value <= j.diagram.continuation.upper))
      cont.fail("range", "does not contain the start value " + j.diagram.continuation.parameter + " = " +
                             short_number(value) + " (model.parameters)");
  } else {
    j.kind = SweepJobKind::optimise;
    const ConfigSection opt = run.root.section("optimise");
    check_initial_state(opt.section("start"), model);
    j.start = orbit_settings(opt.section("start"), opt.section("mesh"));
    const OptimiseSettings o = optimise_settings(run);
    j.problem = o.problem;
    j.optimisation = o.options;
    for (const auto& v : j.problem.variables) {
      refuse_outer(v.parameter, opt, "variables", "a variable of the optimisation cannot be swept");
      const double value = run.model.parameters[model.parameter_index(v.parameter)];
      if (!(value >= v.lower && value <= v.upper))
        opt.fail("variables", "the start " + v.parameter + " = " + short_number(value) +
                                  " (model.parameters) is outside its bounds [" + short_number(v.lower) + ", " +
                                  short_number(v.upper) + "]");
    }
  }
  // Cells run to their end: an interrupt stops the sweep between cells (a second signal at once).
  j.start.interrupt = nullptr;
  j.simulation.integrator.interrupt = nullptr;
  j.diagram.continuation.interrupt = nullptr;
  if (j.diagram.follow) j.diagram.follow->interrupt = nullptr;
  j.optimisation.interrupt = nullptr;
  return j;
}

SweepPlan read_plan(const PreparedRun& run) {
  const Model& model = *run.model.model;
  const ConfigSection sweep = run.root.section("sweep");
  SweepPlan plan;
  const std::string job = sweep.string("job");
  for (const char* other : kJobSections)
    if (other != job && run.root.given(other))
      run.root.fail(other, "section '" + std::string(other) + "' is not used: sweep.job is " + job +
                               " (one job per sweep)");
  read_outer_parameters(sweep, model, plan);
  plan.combination = sweep.string("combine") == "zip" ? SweepCombination::zip : SweepCombination::grid;
  if (plan.combination == SweepCombination::zip)
    for (const auto& p : plan.outer)
      if (p.values.size() != plan.outer.front().values.size())
        sweep.fail("combine", "zip pairs the i-th values, but " + plan.outer.front().name + " has " +
                                  std::to_string(plan.outer.front().values.size()) + " values and " + p.name + " has " +
                                  std::to_string(p.values.size()));
  plan.cell_count = sweep_cell_count(plan.outer, plan.combination);
  if (plan.cell_count > kMaxCellsEver)
    sweep.fail("values", "the grid has " + short_number(plan.cell_count) + " cells, more than swimcont sweeps (" +
                             short_number(kMaxCellsEver) + ")");
  plan.max_cells = static_cast<long>(sweep.integer("max_cells"));
  plan.warm_start = sweep.boolean("warm_start");
  plan.warm_start_max_step = sweep.real("warm_start_max_step");
  if (plan.warm_start && job == "simulate")
    sweep.fail("warm_start", "a simulate cell starts from its initial_state: warm starts are for orbit, continue and optimise");

  plan.job = read_job(run, job, plan);
  SweepJob& j = plan.job;
  j.warm_transient_periods = static_cast<int>(std::min<int64_t>(sweep.integer("warm_start_transient_periods"), 1 << 20));
  plan.columns = sweep_columns(model, j);
  plan.lists = sweep_list_columns(model, j);
  return plan;
}

// The required keys of the sections of the jobs this file does not run are not required.
void exempt_other_jobs(const ConfigDocument& document, ValidationContext& context) {
  const std::string job = job_of(document);
  for (const auto& kp : accepted_key_paths(*sweep_config_table()))
    for (const char* other : kJobSections)
      if (other != job && kp.path.starts_with(std::string(other) + ".") && kp.spec->required)
        context.provided_elsewhere.insert(kp.path);
}

// The run as prepare_run makes it, with the sections of the other jobs exempt from their required keys.
PreparedRun prepare_sweep(const Command& command, const CommandLine& line) {
  auto document = ConfigDocument::load(*line.config);
  const auto table = command.config_table();
  ValidationContext context;
  if (line.output) context.provided_elsewhere.insert("output");
  if (line.plugin_file) context.provided_elsewhere.insert("model.plugin");
  exempt_other_jobs(*document, context);
  ConfigSection root = validate_config(document, table, context);
  LoadedModel model = load_model(root.section("model"), line.plugin_file);
  fs::path output = line.output ? *line.output : fs::path(root.string("output"));
  if (output.empty()) root.fail("output", "the output folder must not be empty");
  return PreparedRun{document, root, std::move(model), output};
}

// --- Output --------------------------------------------------------------------------------------

// A number in a cell's summary: exact when finite (JSON numbers round-trip), else its text.
json exact_number(double v) { return std::isfinite(v) ? json(v) : json(number_text(v)); }
double number_of(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) return std::strtod(j.get<std::string>().c_str(), nullptr);
  return std::nan("");
}

struct SweepRecord {
  const SweepPlan& plan;
  std::vector<SweepCell> cells;
  std::vector<std::optional<CellResult>> results;

  std::string cell_folder(long k) const { return "cells/" + std::to_string(k); }

  json cell_summary(long k, const CellResult& r) const {
    json j;
    j["cell"] = k;
    json p = json::object();
    for (size_t i = 0; i < plan.outer.size(); ++i) p[plan.outer[i].name] = exact_number(cells[static_cast<size_t>(k)].values[i]);
    j["parameters"] = p;
    j["job"] = to_string(plan.job.kind);
    j["status"] = to_string(r.status);
    j["failure"] = to_string(r.failure);
    if (!r.message.empty()) j["message"] = r.message;
    json m = json::object();
    for (size_t i = 0; i < plan.columns.size(); ++i) m[plan.columns[i]] = exact_number(r.values[i]);
    j["measures"] = m;
    json l = json::object();
    for (size_t i = 0; i < plan.lists.size(); ++i) {
      json values = json::array();
      for (double v : r.lists[i]) values.push_back(exact_number(v));
      l[plan.lists[i]] = values;
    }
    if (!plan.lists.empty()) j["lists"] = l;
    if (plan.warm_start) {
      j["start"] = to_string(r.start);
      json z = json::array();
      for (double v : r.start_state) z.push_back(exact_number(v));
      j["start_state"] = z;  // the successor's warm start: exact, so --resume gives the same table
    }
    j["seconds"] = r.seconds;
    return j;
  }

  // A finished cell of an earlier run (--resume), if its summary is one of this cell.
  std::optional<CellResult> read_cell(const fs::path& folder, long k) const {
    std::ifstream in(folder / cell_folder(k) / "summary.json");
    if (!in) return std::nullopt;
    try {
      const json j = json::parse(in);
      for (size_t i = 0; i < plan.outer.size(); ++i)
        if (number_of(j.at("parameters").at(plan.outer[i].name)) != cells[static_cast<size_t>(k)].values[i]) return std::nullopt;
      CellResult r;
      r.status = j.at("status").get<std::string>() == "completed" ? CellStatus::completed : CellStatus::failed;
      const auto failure = parse_cell_failure(j.at("failure").get<std::string>());
      if (!failure) return std::nullopt;
      r.failure = *failure;
      r.message = j.value("message", "");
      for (const auto& c : plan.columns) r.values.push_back(number_of(j.at("measures").at(c)));
      for (const auto& c : plan.lists) {
        std::vector<double> l;
        for (const auto& v : j.at("lists").at(c)) l.push_back(number_of(v));
        r.lists.push_back(std::move(l));
      }
      if (plan.warm_start) {
        const auto start = parse_cell_start(j.at("start").get<std::string>());
        if (!start) return std::nullopt;
        r.start = *start;
        for (const auto& v : j.at("start_state")) r.start_state.push_back(number_of(v));
      }
      r.seconds = j.value("seconds", 0.0);
      return r;
    } catch (const std::exception&) {
      return std::nullopt;  // a summary that is not one: the cell runs again
    }
  }

  std::string cells_csv() const {
    std::vector<std::string> header{"cell"};
    for (const auto& p : plan.outer) header.push_back(p.name);
    header.emplace_back("status");
    header.emplace_back("failure");
    if (plan.warm_start) header.emplace_back("start");
    for (const auto& c : plan.columns) header.push_back(c);
    for (const auto& c : plan.lists) header.push_back(c);
    std::string out = csv_line(header);
    for (size_t k = 0; k < cells.size(); ++k) {
      std::vector<std::string> row{std::to_string(k)};
      for (double v : cells[k].values) row.push_back(number_text(v));
      const auto& r = results[k];
      row.emplace_back(r ? to_string(r->status) : "not_run");
      row.emplace_back(r ? to_string(r->failure) : "");
      if (plan.warm_start) row.emplace_back(r && plan.job.kind != SweepJobKind::simulate ? to_string(r->start) : "");
      for (size_t i = 0; i < plan.columns.size(); ++i) row.push_back(r ? number_text(r->values[i]) : "");
      for (size_t i = 0; i < plan.lists.size(); ++i) {
        std::string list;
        if (r)
          for (double v : r->lists[i]) {
            if (!list.empty()) list += ';';  // appended, not "" + ...: GCC 12's -Wrestrict false positive
            list += number_text(v);
          }
        row.push_back(list);
      }
      out += csv_line(row);
    }
    return out;
  }

  long finished() const { return static_cast<long>(std::count_if(results.begin(), results.end(), [](const auto& r) { return r.has_value(); })); }
  long failed() const {
    return static_cast<long>(std::count_if(results.begin(), results.end(),
                                           [](const auto& r) { return r && r->status == CellStatus::failed; }));
  }
};

json sweep_description(const SweepRecord& record, int jobs, int ranks) {
  json s;
  s["job"] = to_string(record.plan.job.kind);
  s["combine"] = record.plan.combination == SweepCombination::zip ? "zip" : "grid";
  json outer = json::object();
  for (const auto& p : record.plan.outer) outer[p.name] = p.values;
  s["outer"] = outer;
  s["cells"] = record.cells.size();
  s["finished"] = record.finished();
  s["failed"] = record.failed();
  s["columns"] = record.plan.columns;
  s["list_columns"] = record.plan.lists;
  s["cell_summaries"] = "cells/<k>/summary.json";
  s["warm_start"] = record.plan.warm_start;
  s["threads"] = jobs;
  s["mpi_ranks"] = ranks;
  return s;
}

json resumable_manifest(const PreparedRun& run) {
  json manifest = earlier_manifest(run.output, "sweep");
  json before = manifest.value("resolved_config", json::object()), now = run.root.resolved();
  before.erase("output");
  now.erase("output");
  std::string difference = first_difference(before, now);
  if (difference.empty() && manifest.value("model", json::object()).value("parameters", json()) != run.model.describe()["parameters"])
    difference = "model.parameters";
  if (!difference.empty())
    throw UsageError("--resume: the configuration differs from the one the sweep in " + run.output.string() +
                     " was started with (at '" + difference + "'); resume with the same file");
  return manifest;
}

// Under a launcher of several processes without MPI in this binary, every process would run the
// whole sweep: refused. The launchers' own variables tell (Open MPI, MPICH/Hydra, PMIx, Slurm).
int launcher_process_count() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 1;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[32];
  if (seconds < 60) std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  else if (seconds < 3600) std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(seconds / 60), std::fmod(seconds, 60));
  else std::snprintf(buf, sizeof buf, "%.0f h %02.0f min", std::floor(seconds / 3600), std::floor(std::fmod(seconds, 3600) / 60));
  return buf;
}

// More cells than max_cells without --force: refused at sweep.max_cells with the count and the
// time the sweep would take, estimated from its first cell (run here, on one thread, and timed).
void refuse_large_grid(const PreparedRun& run, const SweepPlan& plan, int workers) {
  spdlog::debug("sweep: {} cells, more than max_cells = {}: timing the first cell for an estimate", short_number(plan.cell_count),
               plan.max_cells);
  const std::vector<SweepCell> first = sweep_cells(
      [&] {
        std::vector<OuterParameter> one = plan.outer;
        for (auto& p : one) p.values.resize(1);
        return one;
      }(),
      plan.combination);
  const CellResult r = run_cell(*run.model.model, cell_parameters(run.model.parameters, plan.outer_index, first.front()), plan.job);
  const double total = r.seconds * plan.cell_count;
  run.root.section("sweep").fail(
      "max_cells", "the grid has " + short_number(plan.cell_count) + " cells, more than max_cells = " +
                       std::to_string(plan.max_cells) + "; its first cell took " + short_number(r.seconds) +
                       " s, so the sweep would take about " + duration_text(total / std::max(workers, 1)) + " on " +
                       std::to_string(std::max(workers, 1)) + " worker(s) (" + duration_text(total) +
                       " of cell time): raise max_cells, or pass --force to run them");
}

// Worker threads (--jobs, default every core; 1 on MPI's rank 0 unless given). A plain swimcont
// started by an MPI launcher would run the whole sweep once per process: refused.
int requested_jobs(const CommandLine& line, bool mpi) {
  if (!g_distribution && launcher_process_count() > 1)
    throw UsageError("this swimcont runs sweeps on threads only, but it was started as one of " +
                     std::to_string(launcher_process_count()) +
                     " processes by an MPI launcher: each would run the whole sweep. " +
#ifdef SWIMCONT_HAVE_MPI
                     "Run `mpirun -n R swimcont_mpi sweep CONFIG` (the MPI build, beside this binary), "
#else
                     "This build has no MPI (CMake did not find it: install libopenmpi-dev and openmpi-bin and "
                     "rebuild for swimcont_mpi), "
#endif
                     "or `swimcont sweep CONFIG --jobs N` on one machine");
  int jobs = mpi ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (auto it = line.values.find("jobs"); it != line.values.end()) {
    char* end = nullptr;
    const long n = std::strtol(it->second.c_str(), &end, 10);
    if (!end || *end || n < (mpi ? 0 : 1) || n > 4096)
      throw UsageError("--jobs " + it->second + ": expected a number of worker threads from " + (mpi ? "0" : "1") +
                       " to 4096");
    jobs = static_cast<int>(n);
  }
  return jobs;
}

// An MPI rank above 0: reads the same file as rank 0, quietly (a mistake is rank 0's to report),
// and runs the cells rank 0 hands it until told to stop.
int serve_cells_as_worker_rank(const Command& command, const CommandLine& line) {
  std::optional<PreparedRun> prepared;
  std::optional<SweepPlan> plan_holder;
  try {
    prepared.emplace(prepare_sweep(command, line));
    plan_holder.emplace(read_plan(*prepared));
  } catch (const std::exception& e) {
    g_distribution->setup_failed(e.what());
    return kExitUsage;
  }
  const SweepPlan& plan = *plan_holder;
  const std::vector<SweepCell> cells = sweep_cells(plan.outer, plan.combination);
  const Model& model = *prepared->model.model;
  g_distribution->serve([&](const CellTask& task) {
    const long k = task.cell;
    if (k < 0 || k >= static_cast<long>(cells.size())) {
      CellResult none;
      none.message = "no such cell";
      return none;
    }
    return run_cell(model, cell_parameters(prepared->model.parameters, plan.outer_index, cells[static_cast<size_t>(k)]),
                    plan.job, &task.warm);
  });
  return kExitSuccess;
}

// One model per worker thread (the nlink model caches per-shape factorisations): the run's own
// for the first, a fresh load of the same section for each other.
class WorkerModels {
 public:
  WorkerModels(const PreparedRun& run, const CommandLine& line, int jobs) {
    loaded_.reserve(static_cast<size_t>(jobs));
    for (int i = 0; i < jobs; ++i) {
      if (i == 0) {
        models_.push_back(run.model.model.get());
        continue;
      }
      loaded_.push_back(load_model(run.root.section("model"), line.plugin_file));
      models_.push_back(loaded_.back().model.get());
    }
  }
  const std::vector<const Model*>& models() const { return models_; }

 private:
  std::vector<LoadedModel> loaded_;
  std::vector<const Model*> models_;
};

// A cell's result as it arrives: its summary written at once, the tables at most every 2 s, the
// progress line with the time left.
class ResultWriter {
 public:
  ResultWriter(SweepRecord& record, OutputFolder& folder, std::function<void()> save_tables, ProgressBar& progress,
               size_t pending)
      : record_(record), folder_(folder), save_tables_(std::move(save_tables)), progress_(progress), pending_(pending) {}

  void operator()(long k, const CellResult& r) {
    record_.results[static_cast<size_t>(k)] = r;
    ++done_;
    try {
      fs::create_directories(folder_.path() / record_.cell_folder(k));
      write_file_atomically(folder_.path() / record_.cell_folder(k) / "summary.json", json_text(record_.cell_summary(k, r)));
      const auto now = std::chrono::steady_clock::now();
      if (now - last_save_ > std::chrono::seconds(2)) {
        save_tables_();
        last_save_ = now;
      }
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = e.what();
    }
    if (r.status == CellStatus::failed) spdlog::debug("cell {}: {}: {}", k, to_string(r.failure), r.message);
    const double left = elapsed() / static_cast<double>(done_) * static_cast<double>(pending_ - static_cast<size_t>(done_));
    progress_.update(record_.finished(), "cells  " + std::to_string(record_.failed()) + " failed  about " +
                                             duration_text(left) + " left" +
                                             (interrupt_requested() ? "  (interrupted: finishing the running cells)" : ""));
  }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }
  const std::string& error() const { return error_; }  // the first write error, or ""

 private:
  SweepRecord& record_;
  OutputFolder& folder_;
  std::function<void()> save_tables_;
  ProgressBar& progress_;
  size_t pending_;
  long done_ = 0;
  std::string error_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_save_ = started_;
};

RunOutcome sweep_outcome(const SweepRecord& record, const std::string& write_error, const CommandLine& line) {
  if (!write_error.empty()) return {RunStatus::failed, write_error};
  const long total = static_cast<long>(record.cells.size());
  if (record.finished() < total) {
    spdlog::warn("interrupted: {} cells not run; `swimcont sweep {} --resume` runs them", total - record.finished(),
                 line.config ? line.config->string() : "CONFIG");
    return {RunStatus::interrupted, "stopped by signal " + std::to_string(interrupt_signal()) + " with " +
                                        std::to_string(total - record.finished()) +
                                        " cells not run; `swimcont sweep CONFIG --resume` runs them"};
  }
  if (record.failed() > 0) spdlog::warn("{} of {} cells failed (cells.csv: status, failure)", record.failed(), total);
  return {RunStatus::completed, ""};
}

int run_sweep(const CommandLine& line) {
  const bool resume = line.flags.count("resume") > 0;
  if (resume && line.force) throw UsageError("--resume adds to an earlier sweep; --force would replace it: choose one");
  const bool mpi = g_distribution && g_distribution->size > 1;
  int jobs = requested_jobs(line, mpi);
  const Command& command = *find_command("sweep");
  if (mpi && g_distribution->rank > 0) return serve_cells_as_worker_rank(command, line);

  PreparedRun run = prepare_sweep(command, line);
  const SweepPlan plan = read_plan(run);
  if (plan.cell_count > static_cast<double>(plan.max_cells) && !line.force && !resume)
    refuse_large_grid(run, plan, mpi ? jobs + g_distribution->size - 1 : jobs);
  if (!resume) check_output_folder(run.output, line.force, line.config);
  SweepRecord record{plan, sweep_cells(plan.outer, plan.combination), {}};
  record.results.resize(record.cells.size());

  std::optional<RunSession> session;
  if (resume) {
    OutputFolder folder = OutputFolder::reopen(run.output);
    const json earlier = resumable_manifest(run);
    folder.adopt(earlier.value("files", std::vector<std::string>{}));
    for (size_t k = 0; k < record.cells.size(); ++k) record.results[k] = record.read_cell(run.output, static_cast<long>(k));
    session.emplace(std::move(folder), RunManifest::resume(earlier, line.arguments));
    spdlog::info("sweep --resume: {} of {} cells finished in {}", record.finished(), record.cells.size(), run.output.string());
  } else {
    session.emplace("sweep", run, line);
  }
  OutputFolder& folder = session->folder();
  const int ranks = mpi ? g_distribution->size : 1;

  std::vector<long> pending;
  for (size_t k = 0; k < record.cells.size(); ++k)
    if (!record.results[k]) pending.push_back(static_cast<long>(k));
  jobs = std::min<int>(jobs, static_cast<int>(std::max<size_t>(pending.size(), mpi ? 0 : 1)));
  const WorkerModels workers(run, line, jobs);
  const Model& model = *run.model.model;  // also with --jobs 0 (MPI: rank 0 only coordinates)
  spdlog::info("sweep: {} cells of `{}` on model '{}' ({} to run), {} worker thread(s){}, output {}", record.cells.size(),
               to_string(plan.job.kind), model.name(), pending.size(), jobs,
               mpi ? " and " + std::to_string(ranks - 1) + " MPI rank(s)" : "", run.output.string());

  auto save_tables = [&] {
    folder.write("cells.csv", record.cells_csv());
    session->manifest().data()["sweep"] = sweep_description(record, jobs, ranks);
    session->checkpoint();
  };
  fs::create_directories(folder.path() / "cells");
  save_tables();

  return session->run([&]() -> RunOutcome {
    ProgressBar progress("sweep", static_cast<long>(record.cells.size()),
                         ProgressBar::stderr_is_terminal() && line.verbosity == Verbosity::normal);
    ResultWriter writer(record, folder, save_tables, progress, pending.size());
    SweepControl control;
    control.stop = interrupt_flag();
    control.remote = mpi ? g_distribution->coordinator : nullptr;
    if (plan.warm_start) {
      control.predecessor = warm_start_predecessors(record.cells, plan.outer, plan.combination, plan.warm_start_max_step);
      control.finished_states.resize(record.cells.size());
      for (size_t k = 0; k < record.cells.size(); ++k)
        if (record.results[k]) control.finished_states[k] = record.results[k]->start_state;
    }
    control.on_result = [&](long k, const CellResult& r) { writer(k, r); };
    run_cells(workers.models(), plan.job, run.model.parameters, plan.outer_index, record.cells, pending, control);
    progress.finish();
    save_tables();
    spdlog::info("sweep: {} of {} cells finished ({} failed) in {}; {}/cells.csv", record.finished(), record.cells.size(),
                 record.failed(), duration_text(writer.elapsed()), run.output.string());
    return sweep_outcome(record, writer.error(), line);
  });
}

}  // namespace

Command sweep_command() {
  return Command{"sweep",
                 "run one job (simulate, orbit, continue, optimise) in every cell of a grid of outer parameter values, "
                 "on every core (--jobs) or MPI ranks; one table of the cells' measures",
                 sweep_config_table,
                 {{"resume", "run the cells an interrupted sweep left in its output folder (same CONFIG)"},
                  {"jobs", "worker threads (default: every core; under MPI: on rank 0, default 1)", true}},
                 run_sweep,
                 exempt_other_jobs};
}

}  // namespace swimcont::app

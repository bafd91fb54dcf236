#include "apps/continue_command.hpp"

#include "output/branch_table.hpp"
#include "output/diagram_files.hpp"
#include "output/run_folder.hpp"

#include "apps/interrupt.hpp"
#include "apps/model_config.hpp"
#include "apps/run_output.hpp"
#include "apps/run_session.hpp"
#include "apps/start_orbit_config.hpp"
#include "continuation/continuation.hpp"
#include "continuation/pitchfork_curve.hpp"
#include "core/errors.hpp"
#include "core/starting_orbit.hpp"

#include <swimcont/diagram_run.hpp>

#include <spdlog/spdlog.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

using json = nlohmann::ordered_json;

// --- Formatting -------------------------------------------------------------------------------

// "16 GB", "6.4 PB": a byte count for people (powers of 1000).
std::string byte_text(double bytes) {
  static const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += separator;
    out += s;
  }
  return out;
}

// --- Settings -----------------------------------------------------------------------------------

struct ContinuePlan {
  DiagramSettings diagram;  // the traces, the switching, the pitchfork curves (follow)
  int free = -1;            // index of the free parameter
};

// Physical memory of this machine, the ceiling of a sensible run.
double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 16e9;
}

// Refuses up front a run that could need more memory than the machine has,
// stating the estimate. Per branch every point keeps its orbit and tangent: 2 vectors of
// `unknowns` = states x NTST x NCOL doubles (twice that on the full period of a switched branch);
// the Newton matrix has unknowns x (states x (NCOL + 1) + 1) nonzeros of 8 + 4 bytes, about
// three times that with the LU factors.

void check_memory(const ConfigSection& cont, const ConfigSection& mesh, const Model& model, bool full_period_possible) {
  const double states = model.state_dimension();
  // With NTST growth on, the points may come to hold the largest mesh.
  const bool grows = mesh.real("tolerance") > 0 && mesh.integer("adapt_every") > 0 && max_ntst_of(mesh) > mesh.integer("ntst");
  const char* mesh_key = grows ? "max_ntst" : "ntst";
  const double ntst = static_cast<double>(grows ? max_ntst_of(mesh) : mesh.integer("ntst")), ncol = static_cast<double>(mesh.integer("ncol"));
  const double points = static_cast<double>(cont.integer("max_points"));
  const double unknowns = states * ntst * ncol * (full_period_possible ? 2.0 : 1.0);
  const double branch_bytes = points * 2.0 * (unknowns + 1.0) * 8.0;
  const double matrix_bytes = 3.0 * unknowns * (states * (ncol + 1.0) + 1.0) * 12.0;
  const double needed = branch_bytes + matrix_bytes, available = physical_memory_bytes();
  if (needed <= available) return;
  const std::string estimate =
      "this run could need about " + byte_text(needed) + " of memory: per branch " + short_number(points) +
      " points x 2 vectors (orbit, tangent) x " + short_number(unknowns) + " unknowns (" + short_number(states) +
      " states x " + (grows ? "max_ntst " : "NTST ") + short_number(ntst) + " x NCOL " + short_number(ncol) +
      (full_period_possible ? " x 2 for a full period" : "") + ") x 8 bytes = " + byte_text(branch_bytes) +
      ", and the Newton matrix with its LU factors, about " + byte_text(matrix_bytes) + "; this machine has " +
      byte_text(available);
  // The mesh is to blame when it cannot carry even a short branch (100 points); else the point count.
  if (matrix_bytes + 100.0 * branch_bytes / points > available) mesh.fail(mesh_key, estimate + (grows ? ": lower max_ntst" : ": lower NTST"));
  cont.fail("max_points", estimate + ": lower max_points (or NTST)");
}

// The index of the model parameter named at `key` of `section`; an unknown name fails there,
// with a did-you-mean or the list of the model's parameters.
int parameter_named_at(const ConfigSection& section, const std::string& key, const Model& model) {
  const std::string name = section.string(key);
  std::vector<std::string> names;
  for (const auto& p : model.parameters()) names.push_back(p.name);
  const auto named = std::find(names.begin(), names.end(), name);
  if (named == names.end()) {
    section.fail(key, "model '" + model.name() + "' has no parameter '" + name + "'" +
                          did_you_mean(name, names, " (it has: " + join(names, ", ") + ")"));
  }
  return static_cast<int>(named - names.begin());
}

// The [lower, upper] list at `key`: two numbers (their order is checked by DiagramSettings::validate).
std::vector<double> range_at(const ConfigSection& section, const std::string& key) {
  const std::vector<double> range = section.real_list(key);
  if (range.size() != 2) section.fail(key, "needs two numbers, [lower, upper]");
  return range;
}

// The first violated invariant of the settings (DiagramSettings::validate, the one source of the
// checks), reported at the key of `cont` it came from.
void fail_on_violations(const DiagramSettings& diagram, const ConfigSection& cont) {
  const auto violations = diagram.validate();
  if (violations.empty()) return;
  static const std::map<std::string, std::pair<std::string, std::string>> key_of = {
      {"continuation.parameter", {"", "parameter"}},
      {"continuation.lower", {"", "range"}},
      {"continuation.log_scale", {"", "scale"}},
      {"continuation.ds", {"step", "initial"}},
      {"continuation.ds_min", {"step", "min"}},
      {"continuation.ds_max", {"step", "max"}},
      {"continuation.max_points", {"", "max_points"}},
      {"continuation.newton_tolerance", {"newton", "tolerance"}},
      {"continuation.newton_max_iterations", {"newton", "max_iterations"}},
      {"continuation.locate_tolerance", {"detect", "tolerance"}},
      {"continuation.adapt_mesh_every", {"mesh", "adapt_every"}},
      {"continuation.mesh_tolerance", {"mesh", "tolerance"}},
      {"continuation.max_ntst", {"mesh", "max_ntst"}},
      {"continuation.linear_solver", {"", "linear_solver"}},
      {"trace_up", {"", "direction"}},
      {"follow.second", {"follow", "parameter"}},
      {"follow.second_lower", {"follow", "range"}},
      {"follow.max_points", {"follow", "max_points"}}};
  const SettingsViolation& v = violations.front();
  const auto it = key_of.find(v.field);
  if (it == key_of.end()) cont.fail("parameter", v.field + " " + v.problem);  // not from a key of the file
  const ConfigSection at = it->second.first.empty() ? cont : cont.section(it->second.first);
  at.fail(it->second.second, v.problem);
}

ContinuePlan read_plan(const PreparedRun& run) {
  const Model& model = *run.model.model;
  const ConfigSection cont = run.root.section("continue");
  const ConfigSection mesh = cont.section("mesh");
  const ConfigSection step = cont.section("step");
  const ConfigSection detect = cont.section("detect");
  const ConfigSection start = cont.section("start");
  ContinuePlan plan;
  ContinuationSettings& settings = plan.diagram.continuation;

  // Checks that need the model, at their key.
  settings.parameter = cont.string("parameter");
  plan.free = parameter_named_at(cont, "parameter", model);
  const std::vector<double> range = range_at(cont, "range");
  const ParameterInfo& info = model.parameters()[plan.free];
  for (double v : range)
    if (!info.admits(v) && !(v == info.lower || v == info.upper))
      cont.fail("range", short_number(v) + " is outside the admissible range " + info.range_text() + " of " +
                             settings.parameter);
  settings.lower = range[0];
  settings.upper = range[1];
  settings.log_scale = cont.string("scale") == "log";
  settings.ds = step.real("initial");
  settings.ds_min = step.real("min");
  settings.ds_max = step.real("max");
  settings.newton_tolerance = cont.section("newton").real("tolerance");
  settings.newton_max_iterations = static_cast<int>(cont.section("newton").integer("max_iterations"));
  settings.detect_bifurcations = detect.boolean("bifurcations");
  settings.locate_tolerance = detect.real("tolerance");
  const std::vector<std::string> measure_names = orbit_measure_names(model);
  auto known_measures = [&](std::string_view key, const std::vector<std::string>& names) {
    for (const auto& n : names)
      if (std::find(measure_names.begin(), measure_names.end(), n) == measure_names.end()) {
        detect.fail(key, "'" + n + "' is not an orbit measure of model '" + model.name() + "'" +
                             did_you_mean(n, measure_names, " (it has: " + join(measure_names, ", ") + ")"));
      }
  };
  const ContinuationSettings defaults = continuation_defaults(model);
  settings.zero_observables = detect.given("zeros") ? detect.string_list("zeros") : defaults.zero_observables;
  settings.extremum_observables = detect.given("extrema") ? detect.string_list("extrema") : defaults.extremum_observables;
  known_measures("zeros", settings.zero_observables);
  known_measures("extrema", settings.extremum_observables);
  settings.user_points = cont.given("user_points") ? cont.real_list("user_points") : std::vector<double>{};
  for (double v : settings.user_points)
    if (!(v >= settings.lower && v <= settings.upper))
      cont.fail("user_points", short_number(v) + " is outside the range [" + short_number(settings.lower) + ", " +
                                   short_number(settings.upper) + "]: no branch can reach it");
  settings.adapt_mesh_every = static_cast<int>(mesh.integer("adapt_every"));
  settings.mesh_tolerance = mesh.real("tolerance");
  if (max_ntst_of(mesh) < mesh.integer("ntst"))
    mesh.fail("max_ntst", "is " + std::to_string(max_ntst_of(mesh)) + ", below ntst = " +
                              std::to_string(mesh.integer("ntst")) + ": it must be at least ntst");
  settings.linear_solver = cont.string("linear_solver");
  const std::string direction = cont.string("direction");
  plan.diagram.trace_up = direction != "down";
  plan.diagram.trace_down = direction != "up";
  plan.diagram.switch_at_pitchforks = cont.string("switch") == "pitchforks";

  // The pitchfork curves in (parameter, follow.parameter).
  const ConfigSection follow = cont.section("follow");
  if (follow.given("parameter")) {
    PitchforkCurveSettings f;
    f.first = settings.parameter;
    f.second = follow.string("parameter");
    parameter_named_at(follow, "parameter", model);
    if (!follow.given("range")) follow.fail("parameter", "needs 'range' beside it, [lower, upper] of " + f.second);
    const std::vector<double> second_range = range_at(follow, "range");
    f.first_lower = range[0];
    f.first_upper = range[1];
    f.first_log = settings.log_scale;
    f.second_lower = second_range[0];
    f.second_upper = second_range[1];
    f.second_log = follow.string("scale") == "log";
    f.max_points = static_cast<int>(std::min<long long>(follow.integer("max_points"), 100000));
    f.linear_solver = settings.linear_solver;
    plan.diagram.follow = f;
  } else if (follow.given("range") || follow.given("scale") || follow.given("max_points")) {
    follow.fail(follow.given("range") ? "range" : follow.given("scale") ? "scale" : "max_points",
                "needs 'parameter', the second parameter to follow the pitchforks in");
  }

  // Start keys that exclude each other.
  if (start.given("run") && start.given("initial_state"))
    start.fail("initial_state", "start either from an earlier run (run, label) or from a simulation "
                                "(initial_state, transient_periods), not both");
  if (start.given("label") && !start.given("run")) start.fail("label", "needs 'run', the folder of the earlier run");
  if (start.given("run") && !start.given("label")) start.fail("run", "a start from an earlier run needs 'label' too");

  // Resources, before any number is narrowed to int.
  check_memory(cont, mesh, model, plan.diagram.switch_at_pitchforks && model.symmetry_sign().has_value());
  if (cont.integer("max_points") > INT_MAX) cont.fail("max_points", "must be at most " + std::to_string(INT_MAX));
  if (mesh.integer("ntst") > INT_MAX) mesh.fail("ntst", "must be at most " + std::to_string(INT_MAX));
  if (max_ntst_of(mesh) > INT_MAX / 2) mesh.fail("max_ntst", "must be at most " + std::to_string(INT_MAX / 2));
  settings.max_ntst = static_cast<int>(max_ntst_of(mesh));
  settings.max_points = static_cast<int>(cont.integer("max_points"));
  settings.interrupt = interrupt_flag();
  if (plan.diagram.follow) plan.diagram.follow->interrupt = settings.interrupt;
  fail_on_violations(plan.diagram, cont);
  return plan;
}

// --- Start orbits -------------------------------------------------------------------------------

StartOrbit start_orbit_of(const PreparedRun& run, const ContinuePlan& plan) {
  const ConfigSection cont = run.root.section("continue");
  const ConfigSection start = cont.section("start");
  const Model& model = *run.model.model;
  if (start.given("run")) {
    // The free parameter comes from the label (it is where the label is on its branch).
    StartOrbit s =
        start_from_label(start, run.root.section("model"), model, run.model.parameters, {plan.diagram.continuation.parameter});
    const double value = s.parameters[plan.free];
    if (!(value >= plan.diagram.continuation.lower && value <= plan.diagram.continuation.upper))
      start.fail("label", "its " + plan.diagram.continuation.parameter + " = " + short_number(value) + " is outside continue.range [" +
                              short_number(plan.diagram.continuation.lower) + ", " + short_number(plan.diagram.continuation.upper) + "]");
    return s;
  }
  const double value = run.model.parameters[plan.free];
  if (!(value >= plan.diagram.continuation.lower && value <= plan.diagram.continuation.upper))
    cont.fail("range", "does not contain the start value " + plan.diagram.continuation.parameter + " = " + short_number(value) +
                           " (model.parameters)");
  return start_from_simulation(start, cont.section("mesh"), model, run.model.parameters,
                               integrator_options(start.section("integrator")));
}

// --- The run's record: every branch, point and special point, merged job by job ----------------

class RunRecord {
 public:
  RunRecord(const Model& model, std::string parameter)
      : table(BranchTable::for_model(model, parameter)), model_(model), parameter_(std::move(parameter)) {}

  BranchTable table;  // the columns of branches.csv (its rows are the branches' rows)
  std::vector<BranchRecord> branches;
  json specials = json::array(), users = json::array();
  json curves = json::array();  // the pitchfork curves (continue.follow), as the summary gives them
  std::vector<int> switched;  // pitchforks whose branch switching is done
  int next_label = 1;

  BranchRecord* find(int id) {
    for (auto& b : branches)
      if (b.id == id) return &b;
    return nullptr;
  }
  // Adds the branch `b` of a job: as a new branch (target 0) or appended to branch `target`,
  // whose last point is b's first (drop_first). Labels become b's label + label_offset
  // (renumber_job_branch); the profiles of the labelled points are written at once.
  int merge(Branch& b, int target, bool drop_first, const std::string& origin, int label_offset, OutputFolder& folder) {
    BranchRecord* rec = target > 0 ? find(target) : nullptr;
    if (!rec) {
      BranchRecord fresh;
      fresh.id = static_cast<int>(branches.size()) + 1;
      fresh.formulation = formulation_name(b.symmetry);
      fresh.origin = origin;
      fresh.parent = b.parent;
      fresh.parent_label = b.parent_label;
      branches.push_back(std::move(fresh));
      rec = &branches.back();
      drop_first = false;
    }
    const size_t first = drop_first && !b.points.empty() ? 1 : 0;
    if (first == 1 && !rec->rows.empty() && rec->rows.back().type == "end")
      rec->rows.back().type = "resumed";  // no longer the end: the branch goes on from here
    const int index_offset = static_cast<int>(rec->rows.size()) - static_cast<int>(first);
    next_label = renumber_job_branch(b, first, label_offset, rec->id, index_offset, next_label);
    std::filesystem::create_directories(folder.path() / "profiles");
    std::vector<OutputFolder::NamedContent> profiles;
    for (size_t i = first; i < b.points.size(); ++i) {
      const BranchPoint& pt = b.points[i];
      if (pt.label > 0) {
        rec->labels.push_back(pt.label);
        const std::string base = "profiles/label_" + std::to_string(pt.label);
        profiles.emplace_back(base + ".csv", profile_csv(pt, model_));
        profiles.emplace_back(base + ".json", json_text(profile_json(pt, model_, rec->id), -1));
      }
      rec->rows.push_back(table.row_of(pt, rec->id, static_cast<int>(rec->rows.size()), model_.parameter_index(parameter_)));
    }
    folder.write_group(profiles);
    for (const SpecialPoint& sp : b.special_points)
      (sp.type == SpecialPointType::user ? users : specials).push_back(special_point_json(sp, model_, parameter_));
    rec->stop = b.stop;
    rec->stop_reason = b.stop_message;
    return rec->id;
  }

  json* special(int label) {
    for (auto& s : specials)
      if (s["label"] == label) return &s;
    return nullptr;
  }

  bool anything_computed() const {
    for (const auto& b : branches)
      if (b.rows.size() > 1) return true;
    return false;
  }

  std::string branches_csv() const {
    std::string out = csv_line(table.columns());
    for (const auto& b : branches)
      for (const auto& row : b.rows) out += table.csv_row(row);
    return out;
  }

  // summary.json and the manifest's branches (output/diagram_files.hpp).
  json summary(const std::string& status) const {
    return diagram_summary_json({model_, parameter_, table, branches, specials, users, curves}, status);
  }
  json manifest_branches() const { return manifest_branches_json(branches); }

  // The record of an earlier run's folder (--resume), read by the output module's reader
  // (read_run_folder). The manifest is written last after every job, so it is the reference:
  // rows and special points beyond what it lists (a run killed between two writes) are dropped.
  // Throws UsageError when the folder cannot be resumed.
  static RunRecord load(const fs::path& folder, const Model& model, const std::string& parameter) {
    RunRecord r(model, parameter);
    auto refuse = [&](const std::string& why) {
      throw UsageError("cannot resume the run in " + folder.string() + ": " + why);
    };
    RunFolder earlier;
    try {
      earlier = read_run_folder(folder);
    } catch (const OutputFormatError& e) {
      refuse(e.what());
    }
    if (!earlier.manifest.contains("branches"))
      refuse("its manifest lists no branches: the run ended before it saved one; start it again with --force");
    std::map<int, size_t> points_of;
    for (const ManifestBranch& m : earlier.manifest_branches) {
      BranchRecord b;
      b.id = m.id;
      b.formulation = formulation_name(m.formulation);
      b.origin = to_string(m.origin);
      b.parent = m.parent;
      b.parent_label = m.parent_label;
      b.stop = m.stop;
      b.stop_reason = m.stop_reason;
      b.labels = m.labels;
      for (int l : b.labels) r.next_label = std::max(r.next_label, l + 1);
      points_of[b.id] = m.points;
      r.branches.push_back(std::move(b));
    }
    if (earlier.manifest.contains("switched_at")) r.switched = earlier.manifest["switched_at"].get<std::vector<int>>();

    if (!earlier.branches) {
      if (!r.branches.empty()) refuse("branches.csv is missing");
    } else {
      if (earlier.branches->columns() != r.table.columns())
        refuse("branches.csv has other columns than this configuration writes (" + join(earlier.branches->columns(), ",") + ")");
      for (BranchRow& row : earlier.branches->rows) {
        BranchRecord* b = r.find(row.branch);
        if (!b || b->rows.size() >= points_of[b->id]) continue;
        b->rows.push_back(std::move(row));
      }
    }
    std::set<int> labels;
    for (auto& b : r.branches) {
      if (b.rows.size() != points_of[b.id])
        refuse("branches.csv has " + std::to_string(b.rows.size()) + " rows of branch " + std::to_string(b.id) +
               ", its manifest " + std::to_string(points_of[b.id]));
      if (!b.rows.empty() && b.rows.back().type == "resumed") b.rows.back().type = "end";
      labels.insert(b.labels.begin(), b.labels.end());
    }
    for (const auto& [records, list] : {std::pair{&earlier.special_points, &r.specials}, std::pair{&earlier.user_points, &r.users}})
      for (const SpecialPointRecord& s : *records)
        if (labels.count(s.label)) list->push_back(s.entry);
    return r;
  }

 private:
  const Model& model_;
  std::string parameter_;
};

// --- Progress -----------------------------------------------------------------------------------

// One compact progress line per step (Ceres- and BifurcationKit-style); run_diagram reports the
// record's branch ids and labels (branch 0: recomputed on resume and dropped, not printed).
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, std::string parameter)
      : enabled_(enabled), color_(enabled && isatty(STDERR_FILENO)), parameter_(std::move(parameter)) {}

  void operator()(const StepReport& r) {
    if (!enabled_ || r.branch == 0) return;
    if (r.finished) {
      std::fprintf(stderr, "branch %d: %s\n", r.branch, r.finished->stop_message.c_str());
      return;
    }
    if (r.special) {
      const SpecialPoint& sp = *r.special;
      std::string what = to_string(sp.type);
      if (!sp.observable.empty()) what += " of " + sp.observable;
      if (!sp.note.empty()) what += " (" + sp.note + ")";
      std::fprintf(stderr, "%s  >> %-3d %-16s branch %d  %s = %-14.10g  %s%s\n", color_ ? "\033[1;33m" : "", sp.label,
                   to_string(sp.type), r.branch, parameter_.c_str(), r.parameter, what.c_str(), color_ ? "\033[0m" : "");
      return;
    }
    if (r.branch != last_branch_) lines_ = 0;  // a header for every branch, and every 20 lines
    last_branch_ = r.branch;
    if (lines_++ % 20 == 0)
      std::fprintf(stderr, "%6s %5s  %-14s %-12s %-10s %3s  %-10s %s\n", "branch", "step", parameter_.c_str(), "norm",
                   "ds", "it", "max|mu|", "stable");
    std::fprintf(stderr, "%6d %5d  %-14.8g %-12.6g %-10.3g %3d  %-10.6g %s\n", r.branch, r.step, r.parameter, r.norm,
                 r.ds, r.newton_iterations, r.max_multiplier, r.stable ? "yes" : "no");
  }

 private:
  bool enabled_, color_;
  std::string parameter_;
  int lines_ = 0, last_branch_ = 0;
};

// --- The store: the record and the output folder under run_diagram ------------------------------

// run_diagram's store for `swimcont continue`: the record (RunRecord) and the folder. A job's
// branch is merged into the record with its labelled orbits written at once; after every job the
// tables, then the manifest (what --resume trusts) are written.
class FolderStore final : public DiagramStore {
 public:
  FolderStore(const PreparedRun& run, RunRecord& record, OutputFolder& folder, RunManifest& manifest)
      : run_(run), model_(*run.model.model), record_(record), folder_(folder), manifest_(manifest) {}

  std::vector<StoredBranch> branches() const override {
    std::vector<StoredBranch> out;
    for (const BranchRecord& rec : record_.branches) {
      StoredBranch b;
      b.id = rec.id;
      b.origin = *parse_branch_origin(rec.origin);  // checked when the record was read (read_run_folder)
      b.parent = rec.parent;
      b.parent_label = rec.parent_label;
      b.symmetry = rec.formulation == "symmetric" ? OrbitSymmetry::half_period : OrbitSymmetry::none;
      b.stop = rec.stop;
      b.stop_message = rec.stop_reason;
      for (const BranchRow& row : rec.rows) b.points.push_back({row.parameter, row.label, row.type});
      for (const auto& s : record_.specials) {
        if (s["branch"] != rec.id || s["type"] != "pitchfork") continue;
        StoredPitchfork& p = b.pitchforks.emplace_back();
        p.label = s["label"].get<int>();
        if (s.contains("stable_before")) p.stable_before = s["stable_before"].get<bool>();
        if (s.contains("stable_after")) p.stable_after = s["stable_after"].get<bool>();
        p.criticality = s.value("criticality", std::string());
      }
      out.push_back(std::move(b));
    }
    return out;
  }
  std::vector<int> switched() const override { return record_.switched; }
  int next_label() const override { return record_.next_label; }
  Orbit labelled_orbit(int label) const override {
    return load_labelled_orbit(folder_.path(), label, model_, run_.model.parameters);
  }
  int add(Branch& b, int target, BranchOrigin origin, int label_offset) override {
    return record_.merge(b, target, target > 0, to_string(origin), label_offset, folder_);
  }
  void set_stop(int id, StopReason stop, const std::string& message) override {
    BranchRecord& rec = *record_.find(id);
    rec.stop = stop;
    rec.stop_reason = message;
  }
  void set_criticality(int label, const std::string& criticality) override {
    if (json* s = record_.special(label)) (*s)["criticality"] = criticality;
  }
  void mark_switched(int label) override { record_.switched.push_back(label); }
  void job_finished() override {
    save_tables(RunStatus::running);
    manifest_.write(folder_);
  }

  // Writes the tables and puts the branches into the manifest, which is written after them
  // (last: it is what a resumed run trusts): after every job, and by the session at the end.
  void save_tables(RunStatus status) {
    folder_.write_group({{"branches.csv", record_.branches_csv()},
                         {"special_points.json", json_text(record_.specials)},
                         {"user_points.json", json_text(record_.users)},
                         {"summary.json", json_text(record_.summary(to_string(status)))}});
    manifest_.data()["branches"] = record_.manifest_branches();
    manifest_.data()["switched_at"] = record_.switched;
  }

  // The pitchfork curves (continue.follow) to pitchfork_curves.csv; the summary gets each
  // curve's extent (output/diagram_files.hpp).
  void write_curves(const std::vector<FollowedCurve>& curves, const PitchforkCurveSettings& follow) {
    folder_.write("pitchfork_curves.csv", pitchfork_curves_csv(curves, model_, follow));
    record_.curves = pitchfork_curves_json(curves, model_, follow);
  }

 private:
  const PreparedRun& run_;
  const Model& model_;
  RunRecord& record_;
  OutputFolder& folder_;
  RunManifest& manifest_;
};

// --- Resume -------------------------------------------------------------------------------------

// The earlier run's manifest, if it may be resumed with this configuration; UsageError otherwise.
json resumable_manifest(const PreparedRun& run) {
  json manifest = earlier_manifest(run.output, "continue");
  const std::string status_text = manifest.value("status", "");
  const std::optional<RunStatus> status = parse_run_status(status_text);
  if (!status)
    throw UsageError("--resume: the manifest of " + run.output.string() + " has status '" + status_text +
                     "', which no swimcont writes (running, completed, interrupted, failed): not resumed");
  if (*status == RunStatus::completed)
    throw UsageError("--resume: the run in " + run.output.string() +
                     " is already completed: nothing to resume (start a new run with another --output, or --force)");
  // "running" with the folder's lock free (OutputFolder::reopen took it): killed without the
  // chance to say so.
  if (*status == RunStatus::running)
    spdlog::warn("the run in {} ended without saying so (killed?): resuming from its last saved branch",
                 run.output.string());
  // The same configuration, or the branches would not fit together.
  json before = manifest.value("resolved_config", json::object()), now = run.root.resolved();
  before.erase("output");
  now.erase("output");
  std::string difference = first_difference(before, now);
  if (difference.empty()) {
    const json model_before = manifest.value("model", json::object()), model_now = run.model.describe();
    for (const char* key : {"plugin", "options", "parameters"})
      if (model_before.value(key, json()) != model_now[key]) difference = std::string("model.") + key;
  }
  if (!difference.empty())
    throw UsageError("--resume: the configuration differs from the one the run in " + run.output.string() +
                     " was started with (at '" + difference + "'); resume with the same file");
  return manifest;
}

// --- The command --------------------------------------------------------------------------------

// The printed summary: special points, then how each branch ended.
void print_run_summary(const RunRecord& record, const std::string& parameter, Verbosity verbosity) {
  if (verbosity != Verbosity::quiet) {
    std::vector<json> all;
    for (const auto& list : {&record.specials, &record.users})
      for (const auto& s : *list) all.push_back(s);
    std::sort(all.begin(), all.end(), [](const json& a, const json& b) { return a["label"] < b["label"]; });
    std::fprintf(stderr, "\n%-5s %-16s %-12s %6s  %-16s %-8s %-14s %s\n", "label", "type", "observable", "branch",
                 parameter.c_str(), "stable", "criticality", "note");
    for (const auto& s : all)
      std::fprintf(stderr, "%-5d %-16s %-12s %6d  %-16.10g %-8s %-14s %s\n", s["label"].get<int>(),
                   s["type"].get<std::string>().c_str(), s.value("observable", "").c_str(), s["branch"].get<int>(),
                   s["parameters"][parameter].get<double>(), s["stable"].get<bool>() ? "yes" : "no",
                   s.value("criticality", "").c_str(), s.value("note", "").c_str());
    std::fprintf(stderr, "\n%6s %-10s %-8s %6s  %s\n", "branch", "formulation", "origin", "points", "stop reason");
    for (const auto& b : record.branches)
      std::fprintf(stderr, "%6d %-10s %-8s %6zu  %s\n", b.id, b.formulation.c_str(), b.origin.c_str(), b.rows.size(),
                   b.stop_reason.c_str());
  }
  for (const auto& b : record.branches)
    if (!is_regular_end(b.stop) && b.stop != StopReason::interrupted)
      spdlog::warn("branch {} stopped early: {}", b.id, b.stop_reason);
}

int run_continue(const CommandLine& line) {
  const bool resume = line.flags.count("resume") > 0;
  if (resume && line.force) throw UsageError("--resume adds to an earlier run; --force would replace it: choose one");
  const Command& command = *find_command("continue");
  PreparedRun run = prepare_run(command, line, /*reuse_output=*/true);
  const Model& model = *run.model.model;
  const ContinuePlan plan = read_plan(run);
  if (!resume) check_output_folder(run.output, line.force, line.config);  // after the file's own checks, before any work

  // Everything that can be checked is checked before the folder is touched; a resumed folder is
  // locked before its manifest is read, so that two resumes cannot both run.
  std::optional<StartOrbit> start;
  std::optional<OutputFolder> reopened;
  std::optional<json> earlier;
  if (resume) {
    reopened.emplace(OutputFolder::reopen(run.output));
    earlier = resumable_manifest(run);
  } else {
    start = start_orbit_of(run, plan);
  }
  RunRecord record = earlier ? RunRecord::load(run.output, model, plan.diagram.continuation.parameter)
                             : RunRecord(model, plan.diagram.continuation.parameter);

  std::optional<RunSession> session;
  if (earlier) {
    reopened->adopt(earlier->value("files", std::vector<std::string>{}));
    session.emplace(std::move(*reopened), RunManifest::resume(*earlier, line.arguments));
  } else {
    session.emplace("continue", run, line);
    json start_parameters = json::object();
    for (int i = 0; i < model.parameter_count(); ++i) start_parameters[model.parameters()[i].name] = start->parameters[i];
    session->manifest().data()["start_parameters"] = start_parameters;
    session->checkpoint();
  }
  OutputFolder& folder = session->folder();

  ProgressPrinter printer(line.verbosity != Verbosity::quiet, plan.diagram.continuation.parameter);
  FolderStore store(run, record, folder, session->manifest());
  DiagramRunObserver observer;
  observer.on_step = [&printer](const StepReport& r) { printer(r); };
  observer.curves.starting = [&plan](const SpecialPoint& from, int direction) {
    const PitchforkCurveSettings& f = *plan.diagram.follow;
    spdlog::info("following pitchfork {} in {} and {} ({} {})", from.label, f.first, f.second, f.second,
                 direction > 0 ? "increasing" : "decreasing");
  };
  observer.curves.finished = [](const FollowedCurve& c) {
    spdlog::info("  {} points: {}", c.curve.points.size(), c.curve.stop_message);
  };
  // The start orbit when no saved branch holds it (a fresh run; a resume killed before one was saved).
  auto start_orbit = [&]() -> Orbit { return start ? *start : start_orbit_of(run, plan); };
  auto interrupted = [&plan] { return plan.diagram.continuation.interrupt && plan.diagram.continuation.interrupt->load(); };
  if (start)
    spdlog::info("continue: model '{}', {} in [{}, {}] from {} = {}, {} formulation, NTST {} NCOL {}", model.name(),
                 plan.diagram.continuation.parameter, short_number(plan.diagram.continuation.lower), short_number(plan.diagram.continuation.upper),
                 plan.diagram.continuation.parameter, short_number(start->parameters[plan.free]),
                 formulation_name(start->system->symmetry()), start->system->mesh().ntst(), start->system->mesh().ncol());
  else
    spdlog::info("continue --resume: {} branches saved in {}", record.branches.size(), run.output.string());

  return session->run([&]() -> RunOutcome {
    std::string failure;
    try {
      const std::vector<FollowedCurve> curves =
          run_diagram(model, run.model.parameters, plan.diagram, store, start_orbit, observer);
      // The curves finished before an interrupt are kept too (a resume follows them all again).
      if (plan.diagram.follow && (!curves.empty() || !interrupted())) store.write_curves(curves, *plan.diagram.follow);
    } catch (const std::exception& e) {
      failure = e.what();
    }

    // The status, then everything written with it.
    RunOutcome outcome;
    if (!failure.empty()) {
      outcome = {RunStatus::failed, failure};
    } else if (interrupt_requested() || interrupted()) {
      outcome = {RunStatus::interrupted, "stopped by signal " + std::to_string(interrupt_signal()) +
                                             "; `swimcont continue CONFIG --resume` continues it"};
    } else if (!record.anything_computed()) {
      std::vector<std::string> reasons;
      for (const auto& b : record.branches) reasons.push_back("branch " + std::to_string(b.id) + ": " + b.stop_reason);
      outcome = {RunStatus::failed, "no branch got beyond its start (" + join(reasons, "; ") + ")"};
    }
    store.save_tables(outcome.status);
    print_run_summary(record, plan.diagram.continuation.parameter, line.verbosity);
    if (outcome.status == RunStatus::failed)
      spdlog::error("continuation failed: {} (the branches so far are saved)", outcome.message);
    else if (outcome.status == RunStatus::interrupted)
      spdlog::warn("interrupted; the branches so far are saved; `swimcont continue {} --resume{}` continues the run",
                   line.config ? line.config->string() : "CONFIG",
                   line.output ? " --output " + line.output->string() : "");
    spdlog::info("wrote {} files to {}", folder.files().size(), run.output.string());
    return outcome;
  });
}

}  // namespace

std::shared_ptr<const OptionTable> continue_section_table() {
  static const auto table = [] {
    const auto start = start_section_table();
    const auto mesh = mesh_section_table(/*continuation=*/true);

    auto step = std::make_shared<OptionTable>("step", "pseudo-arclength step size control");
    const ContinuationSettings defaults;  // the single source of the defaults below
    step->add(real_option("initial", "first step").of_field(defaults, "ds"));
    step->add(real_option("min", "smallest step: a branch whose Newton corrector fails even at this step ends there")
                  .of_field(defaults, "ds_min"));
    step->add(real_option("max", "largest step").of_field(defaults, "ds_max"));

    auto newton = std::make_shared<OptionTable>("newton", "the Newton corrector");
    newton->add(real_option("tolerance", "relative size of the last Newton update, or of the bound on the error left after it (docs/theory.md section 6)").of_field(defaults, "newton_tolerance"));
    newton->add(integer_option("max_iterations", "iterations before the step is halved")
                    .of_field(defaults, "newton_max_iterations"));

    auto detect = std::make_shared<OptionTable>("detect", "special points to detect and locate");
    detect->add(boolean_option("bifurcations", "folds, pitchforks, period doublings, tori")
                    .with_default(defaults.detect_bifurcations ? "true" : "false"));
    detect->add(string_list_option("zeros", "orbit measures whose zeros are located, e.g. [d, delta_theta]")
                    .default_described("[d, delta_theta] for swimmers, [] otherwise"));
    detect->add(string_list_option("extrema", "orbit measures whose extrema along the branch are located, e.g. [d, V_bar]")
                    .default_described("[d, V_bar] for swimmers, [] otherwise"));
    detect->add(real_option("tolerance", "location tolerance in the parameter").of_field(defaults, "locate_tolerance"));

    auto follow = std::make_shared<OptionTable>(
        "follow", "follow every pitchfork of the symmetric branches in a second parameter (the stability limit "
                  "curve, as the paper's Fig. 9): pitchfork_curves.csv");
    follow->add(string_option("parameter", "the second parameter").default_described("none: no curves"));
    follow->add(real_list_option("range", "[lower, upper] of the second parameter").default_described("none"));
    follow->add(string_option("scale", "the second parameter (linear) or its logarithm (log) as the curve's coordinate")
                    .with_default("linear")
                    .one_of({"linear", "log"}));
    follow->add(integer_option("max_points", "points per curve").of_field(PitchforkCurveSettings{}, "max_points"));

    auto t = std::make_shared<OptionTable>(
        "continue", "pseudo-arclength continuation of periodic orbits in one parameter, with branch switching");
    t->add(string_option("parameter", "the free parameter (a model parameter)").is_required());
    t->add(real_list_option("range", "[lower, upper] of the free parameter").is_required());
    t->add(string_option("scale", "continuation variable: the parameter (linear) or its logarithm (log, for decades)")
               .with_default("linear")
               .one_of({"linear", "log"}));
    t->add(string_option("direction", "from the start: both ways, up or down").with_default("both").one_of({"both", "up", "down"}));
    t->add(string_option("switch", "switch onto the branches born at pitchforks of symmetric orbits")
               .with_default("pitchforks")
               .one_of({"pitchforks", "none"}));
    t->add(real_list_option("user_points", "parameter values at which every branch is sampled exactly")
               .default_described("none"));
    t->add(integer_option("max_points", "points per branch (a run that could need more memory than the machine has is refused)")
               .of_field(defaults, "max_points"));
    t->add(string_option("linear_solver", "linear solver of the Newton steps (docs/benchmarks.md)")
               .with_default(defaults.linear_solver)
               .one_of(linear_solver_names()));
    t->add(table_option("start", start));
    t->add(table_option("mesh", mesh));
    t->add(table_option("step", step));
    t->add(table_option("newton", newton));
    t->add(table_option("detect", detect));
    t->add(table_option("follow", follow));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> continue_config_table() {
  static const auto table = root_config_table(
      "continue", "swimcont continue: the model, the continuation settings and the output folder",
      continue_section_table());
  return table;
}

DiagramSettings continue_diagram_settings(const PreparedRun& run) { return read_plan(run).diagram; }

Command continue_command() {
  return Command{"continue",
                 "trace branches of periodic orbits in one parameter by pseudo-arclength continuation of the "
                 "collocation problem: stability, folds, pitchforks, period doublings, tori, zeros and extrema, "
                 "branch switching at pitchforks",
                 continue_config_table,
                 {{"resume", "continue an interrupted run in its output folder: every unfinished branch from its "
                             "last saved point, then the branches not yet traced (same CONFIG)"}},
                 run_continue};
}

}  // namespace swimcont::app

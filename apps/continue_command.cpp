#include "apps/continue_command.hpp"

#include "apps/interrupt.hpp"
#include "apps/model_config.hpp"
#include "apps/run_output.hpp"
#include "continuation/continuation.hpp"
#include "core/errors.hpp"
#include "core/starting_orbit.hpp"

#include <spdlog/spdlog.h>

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace swimcont::app {

namespace {

// Branch points beyond this many (collocation values x points) are refused up front (issue 4).
constexpr double kMaxStoredValues = 2e9;

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, end);
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

const char* symmetry_name(OrbitSymmetry s) { return s == OrbitSymmetry::half_period ? "symmetric" : "full"; }

// The special point in the interface of issue 3 (special_points.json).
nlohmann::ordered_json describe_special(const SpecialPoint& sp, const Model& model, const std::string& parameter) {
  nlohmann::ordered_json j;
  j["label"] = sp.label;
  j["type"] = to_string(sp.type);
  if (sp.type == SpecialPointType::zero || sp.type == SpecialPointType::extremum) j["observable"] = sp.observable;
  j["branch"] = sp.branch;
  j["parameters"] = {{parameter, sp.point.p[model.parameter_index(parameter)]}};
  if (sp.stable_before) j["stable_before"] = *sp.stable_before;
  if (sp.stable_after) j["stable_after"] = *sp.stable_after;
  j["stable"] = sp.point.stable;
  if (!sp.criticality.empty()) j["criticality"] = sp.criticality;
  const OrbitMeasures& m = sp.point.measures;
  for (const char* name : {"d", "V_bar", "theta_bar", "delta_theta", "kappa"})
    if (m.has(name)) j[name] = number_or_null(m.get(name));
  j["mean_phi"] = std::vector<double>(m.mean_state.data(), m.mean_state.data() + m.mean_state.size());
  j["amplitude_phi"] =
      std::vector<double>(m.amplitude_state.data(), m.amplitude_state.data() + m.amplitude_state.size());
  j["period"] = m.get("period");
  if (m.has("phase_difference")) j["phase_difference"] = m.get("phase_difference");
  nlohmann::ordered_json others = nlohmann::ordered_json::object();
  for (size_t i = 0; i < m.names.size(); ++i) others[m.names[i]] = number_or_null(m.values[i]);
  j["measures"] = others;
  j["max_multiplier"] = sp.point.multipliers.largest_modulus();
  nlohmann::ordered_json mult = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < sp.point.multipliers.values.size(); ++i)
    mult.push_back({sp.point.multipliers.values[i].real(), sp.point.multipliers.values[i].imag()});
  j["multipliers"] = mult;
  j["formulation"] = symmetry_name(sp.point.system->symmetry());
  j["initial_state"] = [&] {
    const Eigen::VectorXd z = sp.point.system->evaluate(sp.point.u, 0.0);
    return std::vector<double>(z.data(), z.data() + z.size());
  }();
  if (!sp.note.empty()) j["note"] = sp.note;
  return j;
}

// The orbit at a labelled point: a table of z(s) for people and plots...
std::string profile_csv(const BranchPoint& pt, const Model& model) {
  const CollocationSystem& sys = *pt.system;
  const double T = model.period(pt.p);
  std::string out = "s,t";
  for (const auto& s : model.state_names()) out += "," + s;
  out += "\n";
  const int samples = std::max(200, 4 * sys.mesh().ntst() * sys.mesh().ncol());
  for (int k = 0; k <= samples; ++k) {
    const double s = static_cast<double>(k) / samples;
    const Eigen::VectorXd z = sys.evaluate(pt.u, s);
    out += number_text(s) + "," + number_text(T * s);
    for (int i = 0; i < z.size(); ++i) out += "," + number_text(z[i]);
    out += "\n";
  }
  return out;
}

// ...and its exact discretisation, to start a later run from it.
nlohmann::ordered_json profile_json(const BranchPoint& pt, const Model& model) {
  nlohmann::ordered_json j;
  j["label"] = pt.label;
  j["type"] = pt.label_type;
  j["formulation"] = symmetry_name(pt.system->symmetry());
  j["ncol"] = pt.system->mesh().ncol();
  j["mesh"] = pt.system->mesh().points();
  j["unknowns"] = std::vector<double>(pt.u.data(), pt.u.data() + pt.u.size());
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (int i = 0; i < model.parameter_count(); ++i) params[model.parameters()[i].name] = pt.p[i];
  j["parameters"] = params;
  return j;
}

struct StartOrbit {
  std::shared_ptr<CollocationSystem> system;
  Eigen::VectorXd u;
  Eigen::VectorXd parameters;
};

// Start from a labelled point of an earlier run's output folder.
StartOrbit start_from_label(const ConfigSection& start, const Model& model, Eigen::VectorXd parameters,
                            const std::string& free_parameter) {
  const std::filesystem::path folder = start.string("run");
  if (!start.given("label")) start.fail("run", "a start from an earlier run needs 'label' too");
  const int64_t label = start.integer("label");
  const std::filesystem::path file = folder / "profiles" / ("label_" + std::to_string(label) + ".json");
  std::ifstream in(file);
  if (!in) start.fail("label", "no labelled point " + std::to_string(label) + " in " + folder.string() + " (looked for " +
                                   file.string() + ")");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    start.fail("label", file.string() + " is not valid JSON: " + e.what());
  }
  const std::vector<double> mesh = j.at("mesh").get<std::vector<double>>();
  const int ncol = j.at("ncol").get<int>();
  const bool half = j.at("formulation").get<std::string>() == "symmetric";
  const std::vector<double> u = j.at("unknowns").get<std::vector<double>>();
  // The earlier point's parameters, except those this file sets explicitly, and the free one.
  for (auto it = j.at("parameters").begin(); it != j.at("parameters").end(); ++it) {
    const int i = model.parameter_index(it.key());
    if (it.key() == free_parameter) parameters[i] = it.value().get<double>();
  }
  StartOrbit s;
  s.system = std::make_shared<CollocationSystem>(model, CollocationMesh(mesh, ncol),
                                                 half ? OrbitSymmetry::half_period : OrbitSymmetry::none);
  if (static_cast<int>(u.size()) != s.system->size())
    start.fail("label", file.string() + " holds " + std::to_string(u.size()) + " unknowns, its mesh needs " +
                            std::to_string(s.system->size()));
  s.u = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
  s.parameters = parameters;
  return s;
}

// Start from a simulated transient, refined by Newton on the collocation equations.
StartOrbit start_from_simulation(const ConfigSection& start, const ConfigSection& mesh_section, const Model& model,
                                 const Eigen::VectorXd& parameters, const IntegratorOptions& integrator) {
  const int n = model.state_dimension();
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n);
  if (start.given("initial_state")) {
    const auto v = start.real_list("initial_state");
    if (static_cast<int>(v.size()) != n)
      start.fail("initial_state", "has " + std::to_string(v.size()) + " entries, but model '" + model.name() +
                                      "' has " + std::to_string(n) + " states");
    z0 = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  }
  const std::string symmetric = start.string("symmetric");
  if (symmetric == "true" && !model.symmetry_sign())
    start.fail("symmetric", "model '" + model.name() + "' declares no symmetry");
  const int ntst = static_cast<int>(mesh_section.integer("ntst"));
  const int ncol = static_cast<int>(mesh_section.integer("ncol"));
  const int transient = static_cast<int>(start.integer("transient_periods"));
  NewtonOptions newton;
  newton.max_iterations = 40;

  auto attempt = [&](OrbitSymmetry symmetry) -> std::optional<StartOrbit> {
    StartOrbit s;
    s.parameters = parameters;
    s.system = std::make_shared<CollocationSystem>(
        model, CollocationMesh(ntst, ncol, symmetry == OrbitSymmetry::half_period ? 0.5 : 1.0), symmetry);
    s.u = orbit_from_initial_state(*s.system, parameters, z0, transient, integrator);
    const NewtonReport report = solve_collocation(*s.system, parameters, s.u, newton);
    spdlog::debug("start: Newton on the {} formulation: {} in {} iterations (residual {})", symmetry_name(symmetry),
                  report.converged ? "converged" : "failed", report.iterations, short_number(report.residual_norm));
    if (!report.converged) return std::nullopt;
    return s;
  };

  std::optional<StartOrbit> s;
  if (symmetric == "true") {
    s = attempt(OrbitSymmetry::half_period);
  } else {
    s = attempt(OrbitSymmetry::none);
    // auto: a symmetric orbit is followed on half a period (methods.md 3).
    if (s && symmetric == "auto" && model.symmetry_sign() && asymmetry(*s->system, s->u) < 1e-6) {
      auto half = std::make_shared<CollocationSystem>(model, CollocationMesh(ntst, ncol, 0.5), OrbitSymmetry::half_period);
      Eigen::VectorXd u = s->system->transfer(s->u, *half);
      if (solve_collocation(*half, parameters, u, newton).converged) {
        s->system = half;
        s->u = u;
      }
    }
  }
  if (!s)
    start.fail(start.given("initial_state") ? "initial_state" : "transient_periods",
               "Newton on the collocation equations did not converge from the simulated start (try more "
               "transient_periods, another initial_state, or a finer mesh)");
  return *s;
}

// One compact progress line per step (style.md 8).
class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, std::string parameter)
      : enabled_(enabled), color_(enabled && isatty(STDERR_FILENO)), parameter_(std::move(parameter)) {}
  void operator()(const StepReport& r) {
    if (!enabled_) return;
    if (r.finished) {
      std::fprintf(stderr, "branch %d: %zu points, %s\n", r.branch, r.finished->points.size(),
                   r.finished->stop_reason.c_str());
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
    if (r.step % 20 == 0)
      std::fprintf(stderr, "%6s %5s  %-14s %-12s %-10s %3s  %-10s %s\n", "branch", "step", parameter_.c_str(), "norm",
                   "ds", "it", "max|mu|", "stable");
    std::fprintf(stderr, "%6d %5d  %-14.8g %-12.6g %-10.3g %3d  %-10.6g %s\n", r.branch, r.step, r.parameter, r.norm,
                 r.ds, r.newton_iterations, r.max_multiplier, r.stable ? "yes" : "no");
  }

 private:
  bool enabled_, color_;
  std::string parameter_;
};

// A list of names written as "d, delta_theta" (commas or spaces between names).
std::vector<std::string> name_list(const ConfigSection& section, std::string_view key) {
  std::vector<std::string> names;
  std::string current;
  for (char c : section.string(key) + ",") {
    if (c == ',' || c == ' ' || c == '\t') {
      if (!current.empty()) names.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  return names;
}

int run_continue(const CommandLine& line) {
  const Command& command = *find_command("continue");
  PreparedRun run = prepare_run(command, line);
  const Model& model = *run.model.model;
  const ConfigSection cont = run.root.section("continue");
  const ConfigSection mesh = cont.section("mesh");
  const ConfigSection step = cont.section("step");
  const ConfigSection detect = cont.section("detect");
  const ConfigSection start = cont.section("start");

  // Checks that need the model, at their key.
  ContinuationSettings settings;
  settings.parameter = cont.string("parameter");
  int free = -1;
  try {
    free = model.parameter_index(settings.parameter);
  } catch (const Error& e) {
    cont.fail("parameter", e.what());
  }
  const std::vector<double> range = cont.real_list("range");
  if (range.size() != 2) cont.fail("range", "needs two numbers, [lower, upper]");
  if (!(range[0] < range[1])) cont.fail("range", "is empty: lower must be below upper");
  const ParameterInfo& info = model.parameters()[free];
  for (double v : range)
    if (!info.admits(v) && !(v == info.lower || v == info.upper))
      cont.fail("range", short_number(v) + " is outside the admissible range " + info.range_text() + " of " +
                             settings.parameter);
  settings.lower = range[0];
  settings.upper = range[1];
  settings.log_scale = cont.string("scale") == "log";
  if (settings.log_scale && !(range[0] > 0)) cont.fail("scale", "a log scale needs a positive range");
  const double start_value = run.model.parameters[free];
  settings.ds = step.real("initial");
  settings.ds_min = step.real("min");
  settings.ds_max = step.real("max");
  if (settings.ds_min > settings.ds || settings.ds > settings.ds_max)
    step.fail("initial", "needs min <= initial <= max");
  settings.max_points = static_cast<int>(cont.integer("max_points"));
  settings.newton_tolerance = cont.section("newton").real("tolerance");
  settings.newton_max_iterations = static_cast<int>(cont.section("newton").integer("max_iterations"));
  settings.detect_bifurcations = detect.boolean("bifurcations");
  settings.locate_tolerance = detect.real("tolerance");
  const std::vector<std::string> measure_names = orbit_measure_names(model);
  auto known_measure = [&](const ConfigSection& s, std::string_view key, const std::vector<std::string>& names) {
    for (const auto& n : names)
      if (std::find(measure_names.begin(), measure_names.end(), n) == measure_names.end()) {
        std::string list;
        for (const auto& m : measure_names) list += (list.empty() ? "" : ", ") + m;
        s.fail(key, "'" + n + "' is not an orbit measure of model '" + model.name() + "' (it has: " + list + ")");
      }
  };
  const bool locomotion = model.body_velocity_observable() >= 0;
  settings.zero_observables = detect.given("zeros") ? name_list(detect, "zeros")
                              : locomotion          ? std::vector<std::string>{"d", "delta_theta"}
                                                    : std::vector<std::string>{};
  settings.extremum_observables = detect.given("extrema") ? name_list(detect, "extrema")
                                  : locomotion            ? std::vector<std::string>{"d", "V_bar"}
                                                          : std::vector<std::string>{};
  known_measure(detect, "zeros", settings.zero_observables);
  known_measure(detect, "extrema", settings.extremum_observables);
  settings.user_points = cont.given("user_points") ? cont.real_list("user_points") : std::vector<double>{};
  settings.adapt_mesh_every = static_cast<int>(mesh.integer("adapt_every"));
  settings.linear_solver = cont.string("linear_solver");
  const std::string direction = cont.string("direction");
  const std::string switching = cont.string("switch");
  const double stored = static_cast<double>(settings.max_points) * model.state_dimension() * mesh.integer("ntst") *
                        mesh.integer("ncol") * 2.0;
  if (stored > kMaxStoredValues)
    cont.fail("max_points", "max_points x NTST x NCOL x states = " + short_number(stored) +
                                " stored values per branch, more than the limit " + short_number(kMaxStoredValues) +
                                " (about 16 GB): lower max_points or the mesh");
  if (!(start_value >= settings.lower && start_value <= settings.upper) && !start.given("run"))
    cont.fail("range", "does not contain the start value " + settings.parameter + " = " + short_number(start_value));

  // The start orbit.
  StartOrbit orbit = start.given("run")
                         ? start_from_label(start, model, run.model.parameters, settings.parameter)
                         : start_from_simulation(start, mesh, model, run.model.parameters,
                                                 integrator_options(start.section("integrator")));

  // Everything is valid: only now does the output folder come into existence.
  OutputFolder folder(run.output, line.force);
  RunManifest manifest("continue", line.arguments);
  manifest.data().update(describe_input(run));
  manifest.write(folder);

  InterruptGuard interrupt_guard;
  clear_interrupt();
  static std::atomic<bool> interrupt_flag{false};
  interrupt_flag = false;
  settings.interrupt = &interrupt_flag;
  ProgressPrinter printer(line.verbosity != Verbosity::quiet, settings.parameter);
  ContinuationRun continuation(model, orbit.parameters, settings, [&](const StepReport& r) {
    if (interrupt_requested()) interrupt_flag = true;
    printer(r);
  });

  spdlog::info("continue: model '{}', {} in [{}, {}] from {} = {}, {} formulation, NTST {} NCOL {}", model.name(),
               settings.parameter, short_number(settings.lower), short_number(settings.upper), settings.parameter,
               short_number(orbit.parameters[free]), symmetry_name(orbit.system->symmetry()),
               orbit.system->mesh().ntst(), orbit.system->mesh().ncol());
  std::string failure;
  try {
    if (direction == "both" || direction == "up") continuation.trace(orbit.system, orbit.u, +1);
    if ((direction == "both" || direction == "down") && !interrupt_flag) continuation.trace(orbit.system, orbit.u, -1);
    if (switching == "pitchforks") {
      // Branches are appended while switching: collect the pitchforks first.
      std::vector<SpecialPoint> pitchforks;
      for (const auto& b : continuation.branches())
        for (const auto& sp : b.special_points)
          if (sp.type == SpecialPointType::pitchfork && b.symmetry == OrbitSymmetry::half_period) pitchforks.push_back(sp);
      for (const auto& sp : pitchforks) {
        if (interrupt_flag) break;
        continuation.switch_at(sp);
      }
    }
  } catch (const std::exception& e) {
    failure = e.what();
  }

  // Write what exists, whatever happened.
  const auto& branches = continuation.branches();
  const std::vector<std::string> names = orbit_measure_names(model);
  {
    std::string csv = "branch,point,label,type," + settings.parameter + ",norm";
    for (const auto& n : names) csv += "," + n;
    csv += ",max_multiplier,stable,newton_iterations,step,formulation\n";
    for (const auto& b : branches)
      for (size_t i = 0; i < b.points.size(); ++i) {
        const BranchPoint& pt = b.points[i];
        csv += std::to_string(b.id) + "," + std::to_string(i) + "," + std::to_string(pt.label) + "," + pt.label_type +
               "," + number_text(pt.p[free]) + "," + number_text(orbit_norm(*pt.system, pt.u));
        for (const auto& n : names) csv += "," + number_text(pt.measures.has(n) ? pt.measures.get(n) : NAN);
        csv += "," + number_text(pt.multipliers.largest_modulus()) + "," + (pt.stable ? "1" : "0") + "," +
               std::to_string(pt.newton_iterations) + "," + number_text(pt.step) + "," +
               symmetry_name(pt.system->symmetry()) + "\n";
      }
    folder.write("branches.csv", csv);
  }
  // Special points, and the user points (AUTO's UZ) in a file of their own of the same form.
  nlohmann::ordered_json specials = nlohmann::ordered_json::array(), users = nlohmann::ordered_json::array();
  for (const auto& b : branches)
    for (const auto& sp : b.special_points)
      (sp.type == SpecialPointType::user ? users : specials).push_back(describe_special(sp, model, settings.parameter));
  folder.write("special_points.json", specials.dump(2) + "\n");
  folder.write("user_points.json", users.dump(2) + "\n");
  std::filesystem::create_directories(folder.path() / "profiles");
  for (const auto& b : branches)
    for (const auto& pt : b.points)
      if (pt.label > 0) {
        const std::string base = "profiles/label_" + std::to_string(pt.label);
        folder.write(base + ".csv", profile_csv(pt, model));
        folder.write(base + ".json", profile_json(pt, model).dump() + "\n");
      }
  nlohmann::ordered_json bj = nlohmann::ordered_json::array();
  for (const auto& b : branches) {
    nlohmann::ordered_json e;
    e["id"] = b.id;
    e["formulation"] = symmetry_name(b.symmetry);
    e["parent"] = b.parent > 0 ? nlohmann::ordered_json(b.parent) : nlohmann::ordered_json(nullptr);
    e["parent_label"] = b.parent_label > 0 ? nlohmann::ordered_json(b.parent_label) : nlohmann::ordered_json(nullptr);
    std::vector<int> children;
    for (const auto& c : branches)
      if (c.parent == b.id) children.push_back(c.id);
    e["children"] = children;
    e["points"] = b.points.size();
    e["stop_reason"] = b.stop_reason;
    std::vector<int> labels;
    for (const auto& pt : b.points)
      if (pt.label > 0) labels.push_back(pt.label);
    e["labels"] = labels;
    bj.push_back(e);
  }
  manifest.data()["branches"] = bj;

  // The printed summary of the special points.
  if (line.verbosity != Verbosity::quiet) {
    std::fprintf(stderr, "\n%-5s %-16s %-12s %6s  %-16s %-8s %-8s %s\n", "label", "type", "observable", "branch",
                 settings.parameter.c_str(), "stable", "", "note");
    for (const auto& b : branches)
      for (const auto& sp : b.special_points)
        std::fprintf(stderr, "%-5d %-16s %-12s %6d  %-16.10g %-8s %-8s %s\n", sp.label, to_string(sp.type),
                     sp.observable.c_str(), sp.branch, sp.point.p[free], sp.point.stable ? "yes" : "no",
                     sp.criticality.c_str(), sp.note.c_str());
  }

  int status = kExitSuccess;
  if (!failure.empty()) {
    manifest.set_status("failed", failure);
    spdlog::error("continuation failed: {} (the branches so far are saved)", failure);
    status = kExitFailure;
  } else if (interrupt_flag || interrupt_requested()) {
    manifest.set_status("interrupted", "stopped by signal " + std::to_string(interrupt_signal()));
    spdlog::warn("interrupted; the branches so far are saved");
    status = interrupted_exit_status();
  } else {
    manifest.set_status("completed");
  }
  manifest.write(folder);
  spdlog::info("wrote {} files to {}", folder.files().size(), run.output.string());
  return status;
}

}  // namespace

std::shared_ptr<const OptionTable> continue_section_table() {
  static const auto table = [] {
    auto start = std::make_shared<OptionTable>(
        "start", "the first orbit: simulated from initial_state, or a labelled point of an earlier run (run, label)");
    start->add(real_list_option("initial_state", "z(0) of the simulated transient, one number per state")
                   .default_described("zeros"));
    start->add(integer_option("transient_periods", "periods simulated before the orbit is sampled for Newton")
                   .with_default("50")
                   .at_least(0)
                   .at_most(1e6));
    start->add(string_option("symmetric",
                             "follow a symmetric orbit on half a period: true, false, or auto (if the start is symmetric)")
                   .with_default("auto")
                   .one_of({"auto", "true", "false"}));
    start->add(string_option("run", "output folder of an earlier `continue` run to start from").default_described("none"));
    start->add(integer_option("label", "labelled point of that run (see its special_points.json)")
                   .default_described("none")
                   .at_least(1));
    start->add(table_option("integrator", integrator_table()));

    auto mesh = std::make_shared<OptionTable>("mesh", "the collocation mesh");
    mesh->add(integer_option("ntst", "mesh intervals (on the half period for symmetric orbits)")
                  .with_default("50")
                  .at_least(2)
                  .at_most(1e6));
    mesh->add(integer_option("ncol", "Gauss collocation points per interval").with_default("4").at_least(2).at_most(7));
    mesh->add(integer_option("adapt_every", "steps between mesh adaptations (error equidistribution); 0: never")
                  .with_default("3")
                  .at_least(0));

    auto step = std::make_shared<OptionTable>("step", "pseudo-arclength step size control");
    step->add(real_option("initial", "first step").with_default("0.02").greater_than(0));
    step->add(real_option("min", "smallest step before the run stops").with_default("1e-6").greater_than(0));
    step->add(real_option("max", "largest step").with_default("0.3").greater_than(0));

    auto newton = std::make_shared<OptionTable>("newton", "the Newton corrector");
    newton->add(real_option("tolerance", "relative size of the last Newton update").with_default("1e-10").greater_than(0));
    newton->add(integer_option("max_iterations", "iterations before the step is halved").with_default("8").at_least(1).at_most(100));

    auto detect = std::make_shared<OptionTable>("detect", "special points to detect and locate");
    detect->add(boolean_option("bifurcations", "folds, pitchforks, period doublings, tori").with_default("true"));
    detect->add(string_option("zeros", "orbit measures whose zeros are located, e.g. \"d, delta_theta\"")
                    .default_described("\"d, delta_theta\" for swimmers, none otherwise"));
    detect->add(string_option("extrema", "orbit measures whose extrema along the branch are located, e.g. \"d, V_bar\"")
                    .default_described("\"d, V_bar\" for swimmers, none otherwise"));
    detect->add(real_option("tolerance", "location tolerance in the parameter").with_default("1e-8").greater_than(0));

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
    t->add(integer_option("max_points", "points per branch").with_default("2000").at_least(2).at_most(1e9));
    t->add(string_option("linear_solver", "sparse LU of the Newton steps").with_default("klu").one_of({"klu", "umfpack"}));
    t->add(table_option("start", start));
    t->add(table_option("mesh", mesh));
    t->add(table_option("step", step));
    t->add(table_option("newton", newton));
    t->add(table_option("detect", detect));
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

Command continue_command() {
  return Command{"continue",
                 "trace branches of periodic orbits in one parameter by pseudo-arclength continuation of the "
                 "collocation problem: stability, folds, pitchforks, period doublings, tori, zeros and extrema, "
                 "branch switching at pitchforks",
                 continue_config_table,
                 {},
                 run_continue};
}

}  // namespace swimcont::app

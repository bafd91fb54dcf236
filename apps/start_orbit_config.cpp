#include "apps/start_orbit_config.hpp"

#include "apps/run_output.hpp"
#include "apps/interrupt.hpp"
#include "core/errors.hpp"
#include "core/simulation.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <climits>
#include <fstream>
#include <optional>

namespace fs = std::filesystem;

namespace swimcont::app {

using json = nlohmann::ordered_json;

StartOrbit start_from_label(const ConfigSection& start, const ConfigSection& model_section, const Model& model,
                            const Eigen::VectorXd& parameters, const std::set<std::string>& from_label) {
  const fs::path folder = start.string("run");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) start.fail("run", "no such folder: " + folder.string());
  // This file's explicit parameters win over the label's, except those in from_label.
  std::set<std::string> keep;
  for (const auto& e : model_section.map_entries("parameters"))
    if (!from_label.count(e.key)) keep.insert(e.key);
  StartOrbit s;
  try {
    s = load_labelled_orbit(folder, start.integer("label"), model, parameters, keep);
  } catch (const Error& e) {
    start.fail("label", e.what());
  }
  const std::string symmetric = start.string("symmetric");
  if (start.given("symmetric") && symmetric == "true" && s.system->symmetry() != OrbitSymmetry::half_period)
    start.fail("symmetric", "label " + std::to_string(start.integer("label")) +
                                " is a full-period orbit: it cannot be followed on half a period");
  if (symmetric == "false" && s.system->symmetry() == OrbitSymmetry::half_period) {
    // Followed on the full period (docs/theory.md section 5: a symmetric orbit extended by its symmetry).
    auto full = std::make_shared<CollocationSystem>(model, s.system->mesh().doubled(), OrbitSymmetry::none);
    s.u = s.system->transfer(s.u, *full);
    s.system = full;
  }
  return s;
}

void check_time_grid_at(const ConfigSection& section, std::string_view periods_key, const Model& model,
                        const Eigen::VectorXd& parameters, double periods, double samples) {
  const TimeGridCheck grid = check_time_grid(model.period(parameters), periods, samples);
  if (grid.ok()) return;
  if (grid.problem == TimeGridProblem::end_time_overflow || grid.problem == TimeGridProblem::unresolved)
    section.fail(periods_key, grid.reason);
  // The frequency's entry in model.parameters, or the model section when it is the default.
  const std::string& name = model.parameters()[static_cast<size_t>(model.frequency_parameter())].name;
  const YAML::Node& root = section.document().root;
  YAML::Mark mark = section.mark();
  if (root.IsMap() && root["model"] && root["model"].IsMap()) {
    const YAML::Node model_node = root["model"];
    mark = model_node.Mark();
    const YAML::Node params = model_node["parameters"];  // const: a look-up never inserts
    if (params && params.IsMap() && params[name]) mark = params[name].Mark();
  }
  section.fail_at(mark, "model.parameters." + name, grid.reason);
}

StartOrbit start_from_simulation(const ConfigSection& start, const ConfigSection& mesh_section, const Model& model,
                                 const Eigen::VectorXd& parameters, const IntegratorOptions& integrator) {
  OrbitSettings settings;
  if (start.given("initial_state")) {
    const auto v = start.real_list("initial_state");
    settings.initial_state = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  const std::string symmetric = start.string("symmetric");
  settings.symmetry = symmetric == "true"    ? OrbitSymmetryChoice::symmetric
                      : symmetric == "false" ? OrbitSymmetryChoice::full
                                             : OrbitSymmetryChoice::automatic;
  settings.ntst = static_cast<int>(mesh_section.integer("ntst"));
  settings.ncol = static_cast<int>(mesh_section.integer("ncol"));
  settings.mesh_tolerance = mesh_section.real("tolerance");
  settings.max_ntst = static_cast<int>(std::min<long long>(max_ntst_of(mesh_section), INT_MAX / 2));
  settings.transient_periods = static_cast<int>(start.integer("transient_periods"));
  settings.integrator = integrator;
  settings.interrupt = interrupt_flag();
  // The time grid is refused at the frequency's entry or at transient_periods (its own keys).
  check_time_grid_at(start, "transient_periods", model, parameters, std::max(settings.transient_periods, 1),
                     static_cast<double>(settings.ntst) * (settings.ncol + 1));
  OrbitSolution solution;
  try {
    solution = solve_orbit(model, parameters, settings);
  } catch (const SettingsError& e) {
    const SettingsViolation& v = e.violations().front();
    if (v.field == "ntst" || v.field == "ncol") mesh_section.fail(v.field, v.problem);
    start.fail(v.field == "symmetry" ? "symmetric" : v.field, v.problem);
  }
  switch (solution.status) {
    case OrbitStatus::converged: return solution.orbit;
    case OrbitStatus::interrupted: throw IntegrationInterrupted(solution.message);
    case OrbitStatus::step_budget_exceeded:
      start.section("integrator")
          .fail_run("max_steps", solution.message + " (one period of the transient, or of the sampled orbit): raise "
                                 "start.integrator.max_steps, or loosen start.integrator.relative_tolerance / "
                                 "absolute_tolerance if the model is stiff");
    case OrbitStatus::not_converged: break;
  }
  start.fail_run(start.given("initial_state") ? "initial_state" : "transient_periods",
                 "Newton on the collocation equations did not converge from the simulated start (try more "
                 "transient_periods, another initial_state, or a finer mesh)");
}

std::shared_ptr<const OptionTable> start_section_table() {
  static const auto table = [] {
    auto start = std::make_shared<OptionTable>(
        "start", "the first orbit: simulated from initial_state, or a labelled point of an earlier run (run, label)");
    start->add(real_list_option("initial_state", "z(0) of the simulated transient, one number per state")
                   .default_described("zeros"));
    start->add(integer_option("transient_periods", "periods simulated before the orbit is sampled for Newton")
                   .of_field(OrbitSettings{}, "transient_periods"));
    start->add(string_option("symmetric",
                             "follow a symmetric orbit on half a period: true, false, or auto (if the start is symmetric)")
                   .with_default("auto")
                   .one_of({"auto", "true", "false"}));
    start->add(string_option("run", "output folder of an earlier `continue` or `optimise` run to start from")
                   .default_described("none"));
    start->add(integer_option("label", "labelled point of that run (see its special_points.json or summary.json)")
                   .default_described("none")
                   .at_least(1));
    start->add(table_option("integrator", integrator_table()));
    return start;
  }();
  return table;
}

std::shared_ptr<const OptionTable> mesh_section_table(bool continuation) {
  auto mesh = std::make_shared<OptionTable>("mesh", "the collocation mesh");
  const OrbitSettings orbit;
  const ContinuationSettings steps;
  mesh->add(integer_option("ntst", "mesh intervals (on the half period for symmetric orbits)").of_field(orbit, "ntst"));
  mesh->add(integer_option("ncol", "Gauss collocation points per interval").of_field(orbit, "ncol"));
  if (continuation)
    mesh->add(integer_option("adapt_every", "steps between mesh checks: NTST grows or the mesh is redistributed "
                                            "(error equidistribution) when the error estimate asks; 0: never")
                  .of_field(steps, "adapt_mesh_every"));
  mesh->add(real_option("tolerance", "estimated error of the orbit, relative to max(1, max |z|), above which "
                                     "NTST grows (AUTO-07p's estimate); 0: NTST stays fixed")
                .of_field(steps, "mesh_tolerance"));
  mesh->add(integer_option("max_ntst", continuation ? "the largest NTST the growth may reach (on the half period for "
                                                      "symmetric orbits, twice that on full-period branches)"
                                                    : "the largest NTST the growth may reach")
                .default_described(std::to_string(steps.max_ntst) + ", or ntst if larger")
                .within(rule_of<ContinuationSettings>("max_ntst").range));
  return mesh;
}

long long max_ntst_of(const ConfigSection& mesh) {
  return mesh.given("max_ntst") ? mesh.integer("max_ntst")
                                : std::max<long long>(ContinuationSettings{}.max_ntst, mesh.integer("ntst"));
}

}  // namespace swimcont::app

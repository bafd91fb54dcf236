#include "apps/optimise_command.hpp"

#include "apps/interrupt.hpp"
#include "apps/model_config.hpp"
#include "apps/run_output.hpp"
#include "apps/run_session.hpp"
#include "apps/start_orbit_config.hpp"
#include "continuation/gait_optimisation.hpp"
#include "core/errors.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

namespace swimcont::app {

namespace {

using json = nlohmann::ordered_json;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A measure named in the file, known for this model's orbits, or the list of those there are.
void check_measure(const ConfigSection& section, YAML::Mark mark, const std::string& key_path, const std::string& name,
                   const Model& model) {
  if (has_gait_measure(model, name)) return;
  std::vector<std::string> names = orbit_measure_names(model);
  if (has_gait_measure(model, kEfficiency)) names.push_back(kEfficiency);
  names.push_back(kMaxMultiplier);
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  section.fail_at(mark, key_path,
                  "model '" + model.name() + "' has no orbit measure '" + name + "'" +
                      did_you_mean(name, names, "; its measures are: " + known));
}

struct OptimisePlan {
  GaitOptimisationProblem problem;
  GaitOptimisationOptions options;
};

OptimisePlan read_plan(const PreparedRun& run) {
  const Model& model = *run.model.model;
  const ConfigSection opt = run.root.section("optimise");
  OptimisePlan plan;
  GaitOptimisationProblem& problem = plan.problem;
  problem.objective = opt.string("objective");
  check_measure(opt, opt.mark_of("objective"), opt.key_path("objective"), problem.objective, model);
  problem.maximise = opt.string("goal") == "maximise";
  problem.absolute = opt.boolean("absolute");

  const auto variables = opt.map_entries("variables");
  if (variables.empty()) opt.fail("variables", "names no parameter: give at least one, like {omega: [0.5, 20]}");
  std::vector<std::string> names;
  for (const auto& p : model.parameters()) names.push_back(p.name);
  for (const auto& e : variables) {
    const std::string path = opt.key_path("variables") + "." + e.key;
    if (std::find(names.begin(), names.end(), e.key) == names.end()) {
      opt.fail_at(e.key_mark, path, "model '" + model.name() + "' has no parameter '" + e.key + "'" + did_you_mean(e.key, names));
    }
    std::vector<double> bounds;
    for (const auto& x : e.value) bounds.push_back(real_of(x));
    if (bounds.size() != 2 || !(bounds[0] < bounds[1]))
      opt.fail_at(e.value.Mark(), path, "expected [lower, upper] with lower < upper");
    const ParameterInfo& info = model.parameters()[model.parameter_index(e.key)];
    for (double b : bounds)
      if (!info.admits(b))
        opt.fail_at(e.value.Mark(), path,
                    short_number(b) + " is outside the admissible range " + info.range_text() + " of " + e.key);
    problem.variables.push_back({e.key, bounds[0], bounds[1]});
  }

  // at_least and at_most on the same measure make one two-sided constraint.
  for (const char* key : {"at_least", "at_most"})
    for (const auto& e : opt.map_entries(key)) {
      check_measure(opt, e.key_mark, opt.key_path(key) + "." + e.key, e.key, model);
      auto c = std::find_if(problem.constraints.begin(), problem.constraints.end(),
                            [&](const MeasureConstraint& m) { return m.measure == e.key; });
      if (c == problem.constraints.end()) {
        problem.constraints.push_back({e.key, -kInfinity, kInfinity});
        c = problem.constraints.end() - 1;
      }
      (std::string(key) == "at_least" ? c->lower : c->upper) = real_of(e.value);
      if (c->lower > c->upper)
        opt.fail_at(e.key_mark, opt.key_path(key) + "." + e.key,
                    "at_least " + short_number(c->lower) + " is above at_most " + short_number(c->upper));
    }

  GaitOptimisationOptions& options = plan.options;
  options.tolerance = opt.real("tolerance");
  options.max_iterations = static_cast<int>(opt.integer("max_iterations"));
  options.newton.linear_solver = opt.string("linear_solver");
  options.newton.max_iterations = 20;
  const ConfigSection mesh = opt.section("mesh");
  options.mesh_tolerance = mesh.real("tolerance");
  if (max_ntst_of(mesh) < mesh.integer("ntst"))
    mesh.fail("max_ntst", "is " + std::to_string(max_ntst_of(mesh)) + ", below ntst = " + std::to_string(mesh.integer("ntst")));
  // Refused up front: the Newton matrix grows as NTST (n NCOL)^2.
  const double unknowns = static_cast<double>(max_ntst_of(mesh)) * mesh.integer("ncol") * model.state_dimension();
  if (unknowns > 1e7)
    mesh.fail(mesh.given("max_ntst") ? "max_ntst" : "ntst",
              "would need " + short_number(unknowns) + " unknowns per orbit (NTST x NCOL x states), more than 1e7");
  options.max_ntst = static_cast<int>(max_ntst_of(mesh));
  options.interrupt = interrupt_flag();
  return plan;
}

// The start orbit; its variables must lie within their bounds.
StartOrbit start_orbit_of(const PreparedRun& run, const OptimisePlan& plan) {
  const ConfigSection opt = run.root.section("optimise");
  const ConfigSection start = opt.section("start");
  const Model& model = *run.model.model;
  std::set<std::string> variables;
  for (const auto& v : plan.problem.variables) variables.insert(v.parameter);
  StartOrbit s = start.given("run")
                     ? start_from_label(start, run.root.section("model"), model, run.model.parameters, variables)
                     : start_from_simulation(start, opt.section("mesh"), model, run.model.parameters,
                                             integrator_options(start.section("integrator")));
  for (const auto& e : opt.map_entries("variables")) {
    const auto& v = *std::find_if(plan.problem.variables.begin(), plan.problem.variables.end(),
                                  [&](const OptimisationVariable& x) { return x.parameter == e.key; });
    const double value = s.parameters[model.parameter_index(v.parameter)];
    if (!(value >= v.lower && value <= v.upper))
      opt.fail_at(e.value.Mark(), opt.key_path("variables") + "." + e.key,
                  "the start " + v.parameter + " = " + short_number(value) + " (" +
                      (start.given("run") ? "start.label" : "model.parameters") + ") is outside its bounds [" +
                      short_number(v.lower) + ", " + short_number(v.upper) + "]");
  }
  return s;
}

std::string iteration_header(const OptimisePlan& plan) {
  std::vector<std::string> cells{"iteration", "ntst"};
  for (const auto& v : plan.problem.variables) cells.push_back(v.parameter);
  cells.push_back(plan.problem.objective);
  for (const auto& c : plan.problem.constraints) cells.push_back(c.measure);
  for (const char* n : {"dual_infeasibility", "primal_infeasibility", "orbits_solved"}) cells.emplace_back(n);
  return csv_line(cells);
}

std::string iteration_row(const OptimisationIterate& it) {
  std::vector<std::string> cells{std::to_string(it.iteration), std::to_string(it.ntst)};
  for (double v : it.variables) cells.push_back(number_text(v));
  cells.push_back(number_text(it.objective));
  for (double v : it.constraints) cells.push_back(number_text(v));
  cells.push_back(number_text(it.dual_infeasibility));
  cells.push_back(number_text(it.primal_infeasibility));
  cells.push_back(std::to_string(it.orbits_solved));
  return csv_line(cells);
}

json describe_optimum(const GaitOptimum& best, const OptimisePlan& plan, const Model& model, const StartOrbit& start,
                      double start_objective) {
  const GaitOptimisationProblem& problem = plan.problem;
  json j;
  j["status"] = to_string(best.termination);
  j["converged"] = best.converged;
  j["message"] = best.message;
  j["objective"] = {{"measure", problem.objective},
                    {"goal", problem.maximise ? "maximise" : "minimise"},
                    {"absolute", problem.absolute},
                    {"value", number_or_null(best.objective)},
                    {"start_value", number_or_null(start_objective)}};
  json variables = json::object(), bounds = json::object(), at_bound = json::object(), gradient = json::object(),
       start_variables = json::object();
  for (size_t k = 0; k < problem.variables.size(); ++k) {
    const auto& v = problem.variables[k];
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    variables[v.parameter] = best.variables[i];
    start_variables[v.parameter] = start.parameters[model.parameter_index(v.parameter)];
    bounds[v.parameter] = {v.lower, v.upper};
    at_bound[v.parameter] = best.variables_at_bound[k] < 0 ? "lower" : best.variables_at_bound[k] > 0 ? "upper" : "none";
    gradient[v.parameter] = number_or_null(best.gradient[i]);
  }
  j["variables"] = variables;
  j["bounds"] = bounds;
  j["at_bound"] = at_bound;
  j["gradient"] = gradient;
  // The optimality check behind the verdict (docs/theory.md 11, "Verdict").
  json projected = json::object();
  for (size_t k = 0; k < problem.variables.size(); ++k)
    projected[problem.variables[k].parameter] =
        number_or_null(best.optimality.projected_gradient.size() ? best.optimality.projected_gradient[static_cast<Eigen::Index>(k)]
                                                                 : std::numeric_limits<double>::quiet_NaN());
  j["optimality"] = {{"passed", best.optimality.passed},
                     {"tolerance", best.optimality.tolerance},
                     {"stationarity", number_or_null(best.optimality.stationarity)},
                     {"feasibility", number_or_null(best.optimality.feasibility)},
                     {"complementarity", number_or_null(best.optimality.complementarity)},
                     {"projected_gradient", projected}};
  json constraints = json::array();
  for (size_t c = 0; c < problem.constraints.size(); ++c) {
    const auto& k = problem.constraints[c];
    const double value = best.constraint_values[static_cast<Eigen::Index>(c)];
    json e{{"measure", k.measure}, {"value", number_or_null(value)}};
    if (std::isfinite(k.lower)) e["at_least"] = k.lower;
    if (std::isfinite(k.upper)) e["at_most"] = k.upper;
    const double scale = std::max({std::abs(value), std::isfinite(k.lower) ? std::abs(k.lower) : 0.0,
                                   std::isfinite(k.upper) ? std::abs(k.upper) : 0.0, 1e-300});
    e["active"] = std::abs(value - k.lower) <= 1e-6 * scale || std::abs(value - k.upper) <= 1e-6 * scale;
    constraints.push_back(e);
  }
  j["constraints"] = constraints;
  json parameters = json::object();
  for (int i = 0; i < model.parameter_count(); ++i) parameters[model.parameters()[i].name] = best.parameters[i];
  j["parameters"] = parameters;
  if (has_gait_measure(model, kEfficiency)) j[kEfficiency] = number_or_null(gait_measure(best.measures, kEfficiency));
  j["stable"] = best.stable;
  describe_orbit(j, best.measures, best.multipliers, *best.system, best.u);
  j["ntst"] = best.system->mesh().ntst();
  j["ncol"] = best.system->mesh().ncol();
  j["mesh_error"] = best.mesh_error;
  j["iterations"] = best.iterations;
  j["orbits_solved"] = best.orbits_solved;
  j["ipopt_status"] = best.ipopt_status;
  j["label"] = 1;  // profiles/label_1.json: start a `continue` run from the optimum
  return j;
}

int run_optimise(const CommandLine& line) {
  const Command& command = *find_command("optimise");
  PreparedRun run = prepare_run(command, line);
  const Model& model = *run.model.model;
  const OptimisePlan plan = read_plan(run);
  check_output_folder(run.output, line.force, line.config);
  const StartOrbit start = start_orbit_of(run, plan);

  // Everything is valid: only now does the output folder come into existence.
  RunSession session("optimise", run, line);
  OutputFolder& folder = session.folder();

  const double start_objective = gait_measures(*start.system, start.u, start.parameters, {plan.problem.objective})[0];
  spdlog::info("optimise: model '{}', {} {}{} over {} variable(s) from {} = {}, {} formulation, NTST {} NCOL {}",
               model.name(), plan.problem.maximise ? "maximise" : "minimise", plan.problem.absolute ? "|" : "",
               plan.problem.objective + (plan.problem.absolute ? "|" : ""), plan.problem.variables.size(),
               plan.problem.objective, short_number(start_objective), formulation_name(start.system->symmetry()),
               start.system->mesh().ntst(), start.system->mesh().ncol());

  const bool verbose = line.verbosity != Verbosity::quiet;
  std::string history = iteration_header(plan);
  if (verbose) {
    std::fprintf(stderr, "%5s %5s", "iter", "ntst");
    for (const auto& v : plan.problem.variables) std::fprintf(stderr, " %14s", v.parameter.c_str());
    std::fprintf(stderr, " %16s %10s %7s\n", plan.problem.objective.c_str(), "inf_du", "orbits");
  }
  auto progress = [&](const OptimisationIterate& it) {
    history += iteration_row(it);
    folder.write("iterations.csv", history);  // atomically, each iteration: a killed run keeps its history
    if (!verbose) return;
    std::fprintf(stderr, "%5d %5d", it.iteration, it.ntst);
    for (double v : it.variables) std::fprintf(stderr, " %14.8g", v);
    std::fprintf(stderr, " %16.10g %10.2e %7d\n", it.objective, it.dual_infeasibility, it.orbits_solved);
  };

  return session.run([&]() -> RunOutcome {
    std::string failure;
    std::optional<GaitOptimum> best;
    try {
      best = optimise_gait(start.system, start.u, start.parameters, plan.problem, plan.options, progress);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    folder.write("iterations.csv", history);

    RunOutcome outcome;
    if (best) {
      folder.write("summary.json", json_text(describe_optimum(*best, plan, model, start, start_objective)));
      BranchPoint optimum;
      optimum.system = best->system;
      optimum.u = best->u;
      optimum.p = best->parameters;
      optimum.label = 1;
      optimum.label_type = "optimum";
      std::filesystem::create_directories(folder.path() / "profiles");
      folder.write("profiles/label_1.csv", profile_csv(optimum, model));
      folder.write("profiles/label_1.json", json_text(profile_json(optimum, model, 0), -1));
    }
    if (!failure.empty()) {
      outcome = {RunStatus::failed, failure};
      spdlog::error("optimisation failed: {}", failure);
    } else if (best->termination == OptimisationTermination::interrupted) {
      outcome = {RunStatus::interrupted, "stopped by signal " + std::to_string(interrupt_signal()) +
                                             " after iteration " + std::to_string(best->iterations) +
                                             "; the last iterate is saved"};
      spdlog::warn("interrupted; the last iterate is saved");
    } else if (!best->converged) {
      outcome = {RunStatus::failed, std::string("not converged: ") + to_string(best->termination) + ": " +
                                        best->message + "; the last iterate is saved"};
      spdlog::error("the optimisation did not reach a checked optimum ({}: {}); the last iterate is saved",
                    to_string(best->termination), best->message);
    }

    if (best && verbose) {
      std::fprintf(stderr, "\n%-16s %-16s %-16s %s\n", "variable", "optimum", "start", "bound");
      for (size_t k = 0; k < plan.problem.variables.size(); ++k) {
        const auto& v = plan.problem.variables[k];
        const int at = best->variables_at_bound[k];
        std::fprintf(stderr, "%-16s %-16.10g %-16.10g %s\n", v.parameter.c_str(), best->variables[static_cast<Eigen::Index>(k)],
                     start.parameters[model.parameter_index(v.parameter)], at < 0 ? "lower" : at > 0 ? "upper" : "");
      }
      std::fprintf(stderr, "%-16s %-16.10g %-16.10g\n", plan.problem.objective.c_str(), best->objective, start_objective);
      for (size_t c = 0; c < plan.problem.constraints.size(); ++c)
        std::fprintf(stderr, "%-16s %-16.10g\n", plan.problem.constraints[c].measure.c_str(),
                     best->constraint_values[static_cast<Eigen::Index>(c)]);
      std::fprintf(stderr, "\n%s after %d iterations (%d orbits solved), NTST %d; the %s is %s (max |mu| = %.6g)\n",
                   to_string(best->termination), best->iterations, best->orbits_solved, best->system->mesh().ntst(),
                   best->converged ? "optimal gait" : "last iterate", best->stable ? "stable" : "UNSTABLE",
                   best->multipliers.largest_modulus());
    }
    if (best && best->converged && !best->stable)
      spdlog::warn("the optimal gait is unstable (max |mu| = {}): a simulation would leave it",
                   short_number(best->multipliers.largest_modulus()));
    spdlog::info("wrote {} files to {}", folder.files().size(), run.output.string());
    return outcome;
  });
}

}  // namespace

std::shared_ptr<const OptionTable> optimise_section_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>(
        "optimise", "the gait parameters that maximise or minimise a measure of the periodic orbit (Ipopt)");
    t->add(string_option("objective", "the measure to optimise: V_bar, d, efficiency (V_bar^2 / mean_input_power), "
                                      "max_multiplier, or any column of the branch table")
               .is_required());
    t->add(string_option("goal", "maximise or minimise the objective").with_default("maximise").one_of({"maximise", "minimise"}));
    t->add(boolean_option("absolute", "optimise the objective's magnitude (its sign at the start is kept)")
               .with_default("false"));
    t->add(map_option("variables", OptionType::real_list,
                      "the parameters to vary, each with its [lower, upper] bounds, like {omega: [0.5, 20], psi: [0, 3.1416]}")
               .is_required());
    t->add(map_option("at_least", OptionType::real, "lower bounds on measures at the optimum, like {d: 0.01}"));
    t->add(map_option("at_most", OptionType::real, "upper bounds on measures at the optimum, like {mean_input_power: 0.05} "
                                       "({max_multiplier: 1}: a stable gait)"));
    const GaitOptimisationOptions defaults;
    t->add(real_option("tolerance", "Ipopt's tolerance on the optimality conditions, relative to the start's objective")
               .of_field(defaults, "tolerance"));
    t->add(integer_option("max_iterations", "Ipopt iterations per mesh").of_field(defaults, "max_iterations"));
    t->add(string_option("linear_solver", "linear solver of the Newton steps (docs/benchmarks.md)")
               .with_default(defaults.newton.linear_solver)
               .one_of(linear_solver_names()));
    t->add(table_option("start", start_section_table()));
    t->add(table_option("mesh", mesh_section_table(/*continuation=*/false)));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> optimise_config_table() {
  static const auto table = root_config_table(
      "optimise", "swimcont optimise: the model, the optimisation settings and the output folder", optimise_section_table());
  return table;
}

OptimiseSettings optimise_settings(const PreparedRun& run) {
  const OptimisePlan plan = read_plan(run);
  return {plan.problem, plan.options};
}

Command optimise_command() {
  return Command{"optimise",
                 "optimise a gait: the parameters (frequency, phase lag, amplitudes, ...) within bounds that maximise "
                 "or minimise a measure of the periodic orbit (V_bar, d, efficiency), under bounds on other measures, "
                 "with Ipopt",
                 optimise_config_table,
                 {},
                 run_optimise};
}

}  // namespace swimcont::app

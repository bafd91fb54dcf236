#include "apps/simulate_command.hpp"

#include "apps/interrupt.hpp"
#include "apps/model_config.hpp"
#include "apps/progress_bar.hpp"
#include "apps/run_output.hpp"
#include "apps/run_session.hpp"
#include "apps/start_orbit_config.hpp"
#include "core/errors.hpp"

#include <spdlog/spdlog.h>

#include <charconv>
#include <functional>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

namespace swimcont::app {

namespace {

// Trajectory rows beyond this many numbers (about 10 GB of CSV) are refused up front.
constexpr double kMaxTrajectoryValues = 5e8;

void append_number(std::string& line, double v) {
  if (std::isnan(v)) {
    line += "nan";
    return;
  }
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  line.append(buf, end);
}

// periods.csv columns: mean_<observable> is renamed observable_mean_<observable> when a state
// already owns mean_<name> (e.g. an observable named like a state).
std::vector<std::string> period_columns(const Model& model, bool locomotion) {
  std::vector<std::string> c{"period_index", "t_start", "map_change"};
  if (locomotion)
    for (const char* n : {"d", "V_bar", "theta_bar", "delta_theta", "kappa"}) c.emplace_back(n);
  for (const auto& s : model.state_names()) c.push_back("mean_" + s);
  for (const auto& s : model.state_names()) c.push_back("amplitude_" + s);
  std::set<std::string> taken(c.begin(), c.end());
  for (const auto& o : model.observables())
    c.push_back(taken.count("mean_" + o.name) ? "observable_mean_" + o.name : "mean_" + o.name);
  return c;
}

std::string period_row(const PeriodRecord& r) {
  std::string line = std::to_string(r.index);
  auto add = [&](double v) {
    line += ',';
    append_number(line, v);
  };
  add(r.t_start);
  add(r.map_change);
  if (r.has_locomotion)
    for (double v : {r.d, r.V_bar, r.theta_bar, r.delta_theta, r.kappa}) add(v);
  for (double v : r.state_mean) add(v);
  for (double v : r.state_amplitude) add(v);
  for (double v : r.observable_mean) add(v);
  return line + '\n';
}

std::string join_csv(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out + '\n';
}

// What a simulate file asks for, checked against the model at its keys like every other
// configuration error (before the output folder exists).
struct SimulatePlan {
  Eigen::VectorXd z0;
  SimulationOptions options;
  bool locomotion = false;  // the model has a planar body velocity: the pose and d, V_bar, ...
};

SimulatePlan read_plan(const PreparedRun& run) {
  const Model& model = *run.model.model;
  const ConfigSection sim = run.root.section("simulate");
  const int n = model.state_dimension();
  SimulatePlan plan;
  SimulationSection section = read_simulation_section(sim, model);
  plan.z0 = std::move(section.initial_state);
  plan.options = section.options;
  const SimulationOptions& options = plan.options;
  plan.locomotion = has_planar_body_velocity(model);
  const double trajectory_values = (static_cast<double>(options.max_periods) * options.samples_per_period + 1) *
                                   (1 + n + (plan.locomotion ? 3 : 0));
  if (trajectory_values > kMaxTrajectoryValues)
    sim.fail("periods", "periods x samples_per_period would write " + short_number(trajectory_values) +
                            " numbers to trajectory.csv (about " + short_number(trajectory_values * 20 / 1e9) +
                            " GB), more than the limit of " + short_number(kMaxTrajectoryValues) +
                            ": lower periods or samples_per_period");
  // A period double precision cannot resolve (omega ~ 1e300) or overflow (omega ~ 1e-308) is
  // refused at its key. The grid is that of core/simulation.cpp: the statistics samples.
  const int stride = std::max(1, (options.statistics_samples_per_period + options.samples_per_period - 1) /
                                     options.samples_per_period);
  check_time_grid_at(sim, "periods", model, run.model.parameters, static_cast<double>(options.max_periods),
                     static_cast<double>(stride) * options.samples_per_period);
  return plan;
}

// trajectory.csv and periods.csv, streamed into their temporary files as the simulation goes
// (only the last period is kept in memory) and renamed into place by commit().
class SimulationTables {
 public:
  SimulationTables(OutputFolder& folder, const Model& model, bool locomotion)
      : folder_(folder), n_(model.state_dimension()), locomotion_(locomotion),
        trajectory_(folder.open("trajectory.csv")), periods_(folder.open("periods.csv")) {
    std::vector<std::string> header{"t"};
    for (const auto& s : model.state_names()) header.push_back(s);
    if (locomotion)
      for (const char* p : {"x", "y", "theta"}) header.emplace_back(p);
    trajectory_->stream() << join_csv(header);
    periods_->stream() << join_csv(period_columns(model, locomotion));
  }

  void add_sample(double t, const Eigen::VectorXd& z, const Eigen::Vector3d& pose) {
    row_.clear();
    append_number(row_, t);
    for (int i = 0; i < n_; ++i) {
      row_ += ',';
      append_number(row_, z[i]);
    }
    if (locomotion_)
      for (int i = 0; i < 3; ++i) {
        row_ += ',';
        append_number(row_, pose[i]);
      }
    row_ += '\n';
    trajectory_->stream() << row_;
  }
  void add_period(const PeriodRecord& r) { periods_->stream() << period_row(r); }
  // False once a stream can no longer write (a full disk): the run ends then, not after its periods.
  bool good() const { return trajectory_->stream().good() && periods_->stream().good(); }

  // Each file on its own, so that one that cannot be written does not cost the other; the first
  // error, or "".
  std::string commit() {
    std::string error;
    for (AtomicFile* file : {periods_.get(), trajectory_.get()}) {
      try {
        file->commit();
        folder_.record(file == periods_.get() ? "periods.csv" : "trajectory.csv");
      } catch (const std::exception& e) {
        if (error.empty()) error = e.what();
      }
    }
    return error;
  }

 private:
  OutputFolder& folder_;
  int n_;
  bool locomotion_;
  std::unique_ptr<AtomicFile> trajectory_, periods_;
  std::string row_;
};

// The run's log lines and outcome once the simulation has ended.
RunOutcome report_end(const SimulationResult& result, const std::optional<PeriodRecord>& last_period,
                      long periods_done, const std::string& failure, bool interrupted, const SimulatePlan& plan) {
  const double tolerance = plan.options.convergence_tolerance;
  if (!failure.empty()) {
    spdlog::error("simulation failed after {} periods: {}", periods_done, failure);
    return {RunStatus::failed, failure};
  }
  if (interrupted) {
    spdlog::warn("interrupted after {} periods; the results so far are saved", periods_done);
    return {RunStatus::interrupted,
            "stopped by signal " + std::to_string(interrupt_signal()) + " after period " + std::to_string(periods_done) +
                (result.stop == SimulationStop::interrupted ? " (within period " + std::to_string(periods_done + 1) + ")"
                                                           : "")};
  }
  const PeriodRecord& last = *last_period;
  if (result.converged)
    spdlog::info("converged after {} periods (max |z(kT) - z((k-1)T)| = {} < {})", last.index,
                 short_number(last.map_change), short_number(tolerance));
  else if (plan.options.until_converged)
    spdlog::warn("not converged within {} periods: the last period changed the state by {} (tolerance {})", last.index,
                 short_number(last.map_change), short_number(tolerance));
  if (plan.locomotion)
    spdlog::info("last period: d = {}, V_bar = {}, theta_bar = {}, delta_theta = {}", short_number(last.d),
                 short_number(last.V_bar), short_number(last.theta_bar), short_number(last.delta_theta));
  return {RunStatus::completed, ""};
}

}  // namespace

SimulationSection read_simulation_section(const ConfigSection& sim, const Model& model) {
  const int n = model.state_dimension();
  SimulationSection out;
  out.initial_state = Eigen::VectorXd::Zero(n);
  if (sim.given("initial_state")) {
    const auto v = sim.real_list("initial_state");
    if (static_cast<int>(v.size()) != n) {
      std::string names;
      for (const auto& s : model.state_names()) names.append(names.empty() ? "" : ", ").append(s);
      sim.fail("initial_state", "has " + std::to_string(v.size()) + " entries, but model '" + model.name() +
                                    "' has " + std::to_string(n) + " states (" + names + ")");
    }
    out.initial_state = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
  }
  out.options.max_periods = sim.integer("periods");
  out.options.until_converged = sim.boolean("until_converged");
  out.options.convergence_tolerance = sim.real("tolerance");
  out.options.samples_per_period = static_cast<int>(sim.integer("samples_per_period"));
  out.options.integrator = integrator_options(sim.section("integrator"));
  return out;
}

namespace {

int run_simulate(const CommandLine& line) {
  const Command& command = *find_command("simulate");
  PreparedRun run = prepare_run(command, line);
  const Model& model = *run.model.model;
  SimulatePlan plan = read_plan(run);
  SimulationOptions& options = plan.options;

  // Everything is valid: only now does the output folder come into existence.
  RunSession session("simulate", run, line);
  OutputFolder& folder = session.folder();

  const double T = model.period(run.model.parameters);
  spdlog::info("simulate: model '{}' ({}), period T = {}, up to {} periods{}, output {}", model.name(),
               run.model.plugin.path, short_number(T), options.max_periods,
               options.until_converged ? " or until converged" : "", run.output.string());

  return session.run([&]() -> RunOutcome {
    SimulationTables tables(folder, model, plan.locomotion);
    std::optional<PeriodRecord> last_period;
    long periods_done = 0;
    ProgressBar progress("simulate", options.max_periods,
                         ProgressBar::stderr_is_terminal() && line.verbosity == Verbosity::normal);
    SimulationObserver observer;
    observer.on_sample = [&](double t, const Eigen::VectorXd& z, const Eigen::Vector3d& pose) {
      tables.add_sample(t, z, pose);
    };
    observer.on_period = [&](const PeriodRecord& r) {
      last_period = r;
      periods_done = r.index;
      tables.add_period(r);
      progress.update(r.index, "periods  max|dz| " + short_number(r.map_change) + " (tolerance " +
                                   short_number(options.convergence_tolerance) + ")");
      if (plan.locomotion)
        spdlog::debug("period {}: max |dz| = {}, d = {}, delta_theta = {}", r.index, short_number(r.map_change),
                      short_number(r.d), short_number(r.delta_theta));
      else
        spdlog::debug("period {}: max |dz| = {}", r.index, short_number(r.map_change));
      return !interrupt_requested() && tables.good();
    };

    options.keep_all_periods = false;
    // Polled between integration steps: a signal stops even a stiff period within a step.
    options.integrator.interrupt = interrupt_flag();
    std::string failure;
    SimulationResult result;
    try {
      result = simulate(model, run.model.parameters, plan.z0, options, observer);
    } catch (const StepBudgetExceeded& e) {
      failure = std::string(e.what()) + " (simulate.integrator.max_steps = " + std::to_string(e.max_steps()) +
                "): raise simulate.integrator.max_steps (the budget is per output sample), or loosen "
                "simulate.integrator.relative_tolerance if the model is stiff";
    } catch (const std::exception& e) {
      failure = e.what();
    }
    progress.finish();

    // Write what exists, whatever happened.
    std::string write_error = tables.commit();
    if (!write_error.empty() && failure.empty()) failure = write_error;
    const bool interrupted = failure.empty() && (result.stop == SimulationStop::stopped_by_observer ||
                                                 result.stop == SimulationStop::interrupted);
    const std::string stop_reason = !failure.empty() ? "failed" : interrupted ? "interrupted" : to_string(result.stop);
    if (last_period) {
      try {
        folder.write("summary.json",
                     json_text(simulation_summary(model, *last_period, T, options.convergence_tolerance, stop_reason)));
      } catch (const std::exception& e) {
        if (failure.empty()) failure = e.what();
      }
    }
    spdlog::info("wrote {} files to {}", folder.files().size(), run.output.string());
    return report_end(result, last_period, periods_done, failure, interrupted, plan);
  });
}

}  // namespace

std::shared_ptr<const OptionTable> simulate_section_table() {
  static const auto table = [] {
    auto t = std::make_shared<OptionTable>(
        "simulate", "time simulation from an initial state, period by period, until the period map converges");
    t->add(real_list_option("initial_state", "z(0), one number per state of the model (phi_1, phi_2, ... for a swimmer)")
               .default_described("zeros"));
    const SimulationOptions defaults;
    t->add(integer_option("periods", "maximum number of forcing periods T = 2 pi / omega")
               .of_field(defaults, "max_periods"));
    t->add(boolean_option("until_converged", "stop as soon as the period map has converged").with_default(defaults.until_converged ? "true" : "false"));
    t->add(real_option("tolerance", "convergence of the period map: max |z(kT) - z((k-1)T)| below this")
               .of_field(defaults, "convergence_tolerance"));
    t->add(integer_option("samples_per_period", "trajectory.csv rows per period").of_field(defaults, "samples_per_period"));
    t->add(table_option("integrator", integrator_table()));
    return t;
  }();
  return table;
}

std::shared_ptr<const OptionTable> simulate_config_table() {
  static const auto table = root_config_table(
      "simulate", "swimcont simulate: the model, the simulation settings and the output folder",
      simulate_section_table());
  return table;
}

Command simulate_command() {
  return Command{"simulate",
                 "integrate the model from an initial state for a number of periods or until periodic; "
                 "write the trajectory, per-period measures (d, V_bar, means, amplitudes) and a summary",
                 simulate_config_table,
                 {},
                 run_simulate};
}

nlohmann::ordered_json simulation_summary(const Model& model, const PeriodRecord& last, double period,
                                          double tolerance, const std::string& stop_reason) {
  nlohmann::ordered_json s;
  // The paper's names: the last period's values.
  s["d"] = number_or_null(last.d);
  s["V_bar"] = number_or_null(last.V_bar);
  s["theta_bar"] = number_or_null(last.theta_bar);
  s["delta_theta"] = number_or_null(last.delta_theta);
  s["kappa"] = number_or_null(last.kappa);
  s["mean_phi"] = to_vector(last.state_mean);
  s["amplitude_phi"] = to_vector(last.state_amplitude);
  s["period"] = period;
  s["converged"] = last.map_change < tolerance;
  s["periods_run"] = last.index;
  // Context.
  s["model"] = model.name();
  s["state_names"] = model.state_names();
  s["stop_reason"] = stop_reason;
  s["map_change"] = last.map_change;
  s["tolerance"] = tolerance;
  if (!model.angle_states().empty()) {
    // Whole turns of each angle state over the last period (nonzero: a rotating orbit).
    nlohmann::ordered_json winding = nlohmann::ordered_json::object();
    for (const AngleState& a : model.angle_states())
      winding[model.state_names()[static_cast<size_t>(a.state)]] = last.winding[a.state];
    s["winding_per_period"] = winding;
  }
  s["initial_state_of_last_period"] = to_vector(last.state_start);
  s["final_state"] = to_vector(last.state_end);
  s["t_end"] = last.t_end;
  if (last.has_locomotion) s["final_pose"] = {{"x", last.pose_end.x()}, {"y", last.pose_end.y()}, {"theta", last.pose_end.z()}};
  nlohmann::ordered_json observables = nlohmann::ordered_json::object();
  for (int i = 0; i < model.observable_count(); ++i) observables[model.observables()[i].name] = last.observable_mean[i];
  s["mean_observables"] = observables;
  return s;
}

}  // namespace swimcont::app

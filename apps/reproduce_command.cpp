#include "apps/reproduce_command.hpp"

#include "apps/child_process.hpp"

#include "apps/command.hpp"
#include "apps/plot_command.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace swimcont::app {

namespace {

// One run of a shipped example and the plots of its folder.
struct Run {
  std::string example;                 // examples/<example>.yaml
  std::string command;                 // simulate or continue
  std::vector<std::string> plot_args;  // extra arguments of `swimcont plot`
};

struct Figure {
  std::string id;       // fig2 ... fig15
  std::string caption;  // the paper's, shortened
  std::vector<Run> runs;
};

const std::vector<Figure>& paper_figures() {
  static const std::vector<Figure> figures = {
      {"fig2", "Case 1: two identical active-elastic joints; phi_1, phi_2 vs t, phi_1-phi_2 plane, x-y trajectory",
       {{"case1_simulate", "simulate", {}}}},
      {"fig3A", "Case 2: actuated and passive joints with equal stiffness", {{"case2_simulate", "simulate", {}}}},
      {"fig3", "Case 3: actuated joint without stiffness; convergence to mean (pi, 0) and (inset) (-pi, 0)",
       {{"case3a_simulate", "simulate", {}}, {"case3b_simulate", "simulate", {}}}},
      {"fig4", "Case 4: unstable symmetric and two stable asymmetric orbits at omega = 2 (phi_1-phi_2 plane)",
       {{"case4_continue", "continue", {"--y", "mean_phi_1,delta_theta"}}}},
      {"fig5", "Symmetric orbits of cases 1 and 2 vs omega: |d|, |V_bar|, amplitudes of phi_1 and phi_2 (log-log)",
       {{"fig5_case1_continue", "continue", {"--y", "d,V_bar,amplitude_phi_1,amplitude_phi_2"}},
        {"fig5_case2_continue", "continue", {"--y", "d,V_bar,amplitude_phi_1,amplitude_phi_2"}}}},
      {"fig6", "Case 4 vs omega: mean of phi_1 and max |lambda_i|; pitchforks marked",
       {{"case4_continue", "continue", {"--y", "mean_phi_1,max_multiplier"}}}},
      {"fig7", "Case 6 vs omega: mean of phi_1 and net curvature kappa = delta_theta / d",
       {{"case6_continue", "continue", {"--y", "mean_phi_1,kappa,delta_theta"}}}},
      {"fig8", "Mean of phi_1 vs the active joint's stiffness k_1 at omega = 5",
       {{"fig8_continue", "continue", {"--y", "mean_phi_1,max_multiplier"}}}},
      {"fig9", "Stability limit curve of the symmetric orbit in the k_1-omega plane (A_1 = 0.5, A_2 = 0)", {}},
      {"fig10", "Six links, case 7: phi_i vs t and x-y trajectory", {{"case7_simulate", "simulate", {}}}},
      {"fig11", "Case 7: d and V_bar vs omega for two phase lags psi, and d vs psi at omega = 1",
       {{"case7_omega_continue", "continue", {"--y", "d,V_bar"}},
        {"case7_omega_psi_half_pi_continue", "continue", {"--y", "d,V_bar"}},
        {"case7_psi_continue", "continue", {"--y", "d,V_bar"}}}},
      {"fig12", "Case 5 vs omega: signed d, V_bar and the phase difference of phi_1 and phi_2 (k_1 = 0.1, 0.01)",
       {{"case5a_continue", "continue", {"--y", "d,V_bar,phase_difference"}},
        {"case5b_continue", "continue", {"--y", "d,V_bar,phase_difference"}}}},
      {"fig13", "Case 8: phi_i vs t; |d| and |V_bar| vs omega",
       {{"case8_simulate", "simulate", {}}, {"case8_continue", "continue", {"--y", "d,V_bar"}}}},
      {"fig14", "Case 9 at omega = 0.5: symmetric orbit, straight swimming", {{"case9a_simulate", "simulate", {}}}},
      {"fig15", "Case 9 at omega = 1: asymmetric orbit, swimming on an arc; the bifurcation between them",
       {{"case9b_simulate", "simulate", {}}, {"case9_continue", "continue", {"--y", "mean_phi_1,max_multiplier"}}}},
  };
  return figures;
}

fs::path examples_folder() {
  const fs::path exe = this_executable();
  for (const fs::path& candidate : {exe.parent_path().parent_path() / "share" / "swimcont" / "examples",
                                    fs::path(SWIMCONT_SHARE_DIR) / "examples"})
    if (fs::is_directory(candidate)) return candidate;
  throw UsageError("reproduce: cannot find the shipped examples (looked in <prefix>/share/swimcont/examples and " +
                   std::string(SWIMCONT_SHARE_DIR) + "/examples)");
}

// Runs a program without a shell; its output goes to `log`. Returns the exit status (127: not started).
int run_program(const std::vector<std::string>& argv, const fs::path& log) {
  const ChildResult child = run_child(argv, log);
  return child.started ? child.exit_status : 127;
}

// Fig. 9 (A_1 = 0.5, A_2 = 0, k_2 = 1): the pitchfork curve of examples/fig9_continue.yaml (the case-4 pitchforks followed in
// k_1), with, as an independent check drawn over it, the pitchforks of one-parameter runs in
// omega at fixed k_1 (which also show where the curve's tip lies: the last k_1 with two).
bool make_fig9(const fs::path& out, const fs::path& figures, const fs::path& log, bool quiet) {
  const fs::path folder = out / "fig9";
  fs::create_directories(folder);
  const fs::path curve_run = out / "fig9_continue";
  if (run_program({this_executable().string(), "continue", (examples_folder() / "fig9_continue.yaml").string(),
                   "--output", curve_run.string(), "--force", "--quiet"},
                  log) != 0)
    return false;
  std::string csv = "k_1,omega_pitchfork,criticality\n";
  // Denser towards the tip of the curve, where the two pitchforks meet (k_1 ~ 0.015).
  for (double k1 : {0.001, 0.002, 0.003, 0.004, 0.006, 0.008, 0.01, 0.012, 0.013, 0.014, 0.0141, 0.0142, 0.0143,
                    0.0144, 0.0145, 0.015, 0.016, 0.018, 0.02}) {
    char name[64];
    std::snprintf(name, sizeof name, "k1_%.4f", k1);
    const fs::path config = folder / (std::string(name) + ".yaml");
    std::ofstream(config) << "model:\n  plugin: nlink\n  options: {links: 3}\n"
                          << "  parameters: {omega: 3, A_1: 0.5, A_2: 0, k_1: " << k1 << ", k_2: 1}\n"
                          << "continue:\n  parameter: omega\n  range: [0.1, 60]\n  scale: log\n  switch: none\n"
                          << "  start: {symmetric: \"true\", transient_periods: 5}\n  mesh: {ntst: 40}\n"
                          << "  detect: {zeros: \"\", extrema: \"\"}\n";
    const fs::path run = folder / name;
    if (!quiet) std::fprintf(stderr, "  fig9: k_1 = %g\n", k1);
    if (run_program({this_executable().string(), "continue", config.string(), "--output", run.string(), "--force",
                     "--quiet"},
                    log) != 0)
      continue;
    std::ifstream in(run / "summary.json");
    nlohmann::json s;
    try {
      in >> s;
    } catch (...) {
      continue;
    }
    if (!s.contains("pitchfork") || s["pitchfork"].empty())
      csv += std::to_string(k1) + ",none,\n";  // a k_1 beyond the tip
    else
      for (const auto& p : s["pitchfork"])
        csv += std::to_string(k1) + "," + std::to_string(p["omega"].get<double>()) + "," +
               p.value("criticality", std::string("unknown")) + "\n";
  }
  std::ofstream(folder / "stability_limit.csv") << csv;
  // The figure: swimcont.plot.paper (python/swimcont/plot/paper.py), the package `plot` runs.
  std::vector<std::string> command = python_module_command("swimcont.plot.paper");
  command.insert(command.end(), {"fig9", (folder / "stability_limit.csv").string(), curve_run.string(),
                                 (figures / "fig9_stability_limit").string()});
  return run_program(command, log) == 0;
}

}  // namespace

int run_reproduce(const ReproduceOptions& options) {
  for (const std::string& id : options.only)
    if (std::none_of(paper_figures().begin(), paper_figures().end(), [&](const Figure& f) { return f.id == id; })) {
      std::string known;
      for (const Figure& f : paper_figures()) known += (known.empty() ? "" : ", ") + f.id;
      throw UsageError("--only: no figure '" + id + "'; the figures are " + known);
    }
  const fs::path out = options.output.value_or("reproduction");
  if (fs::exists(out) && !fs::is_empty(out) && !options.force)
    throw UsageError("output folder " + out.string() + " exists and is not empty (use --force to reuse it)");
  const fs::path examples = examples_folder();
  const fs::path figures = out / "figures";
  fs::create_directories(figures);
  const fs::path log = out / "reproduce.log";
  const auto start = std::chrono::steady_clock::now();
  std::string index = "# swimcont reproduction of the paper's figures\n\nMade by `swimcont reproduce`; each figure "
                      "below comes from the shipped examples named beside it (their runs are the subfolders).\n\n";
  int failures = 0, made = 0;
  std::set<std::string> done;  // runs shared by several figures are made once
  for (const Figure& figure : paper_figures()) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), figure.id) == options.only.end())
      continue;
    if (!options.quiet) std::fprintf(stderr, "%s: %s\n", figure.id.c_str(), figure.caption.c_str());
    index += "## " + figure.id + "\n" + figure.caption + "\n\n";
    bool ok = true;
    if (figure.id == "fig9") {
      ok = make_fig9(out, figures, log, options.quiet);
      index += "![fig9](figures/fig9_stability_limit.png)\n\n";
    }
    for (const Run& run : figure.runs) {
      const fs::path folder = out / run.example;
      if (!done.count(run.example)) {
        const int status = run_program({this_executable().string(), run.command,
                                        (examples / (run.example + ".yaml")).string(), "--output", folder.string(),
                                        "--force", "--quiet"},
                                       log);
        if (status != 0) {
          std::fprintf(stderr, "  %s: %s failed (exit %d), see %s\n", run.example.c_str(), run.command.c_str(), status,
                       log.c_str());
          ok = false;
          continue;
        }
        done.insert(run.example);
      }
      const fs::path figure_folder = folder / ("figures_" + figure.id);
      std::vector<std::string> plot{this_executable().string(), "plot", folder.string(), "--output",
                                    figure_folder.string(), "--quiet", "--no-animation"};
      plot.insert(plot.end(), run.plot_args.begin(), run.plot_args.end());
      if (run_program(plot, log) != 0) {
        std::fprintf(stderr, "  %s: plot failed, see %s\n", run.example.c_str(), log.c_str());
        ok = false;
        continue;
      }
      // Collect the figures under the paper's names.
      for (const auto& entry : fs::directory_iterator(figure_folder)) {
        if (entry.path().extension() != ".png" && entry.path().extension() != ".svg") continue;
        const std::string name = figure.id + "_" + run.example + "_" + entry.path().filename().string();
        fs::copy_file(entry.path(), figures / name, fs::copy_options::overwrite_existing);
        if (entry.path().extension() == ".png") index += "![" + name + "](figures/" + name + ")\n";
      }
      index += "\n(from `examples/" + run.example + ".yaml`)\n\n";
    }
    if (!ok) ++failures;
    else ++made;
  }
  std::ofstream(out / "index.md") << index;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.quiet)
    std::fprintf(stderr, "reproduce: %d figures in %s/figures (index.md) in %.0f s%s\n", made, out.c_str(), seconds,
                 failures ? ", some failed: see reproduce.log" : "");
  return failures ? kExitFailure : kExitSuccess;
}

CLI::App* add_reproduce_subcommand(CLI::App& app, ReproduceOptions& options) {
  CLI::App* sub = app.add_subcommand(
      "reproduce", "regenerate the figures of the paper's sections 3-5 (Figs. 2-15) from the shipped examples");
  sub->add_option_function<std::string>(
      "-o,--output", [&options](const std::string& output) { options.output = output; },
      "folder for the runs and figures (default: reproduction)");
  sub->add_option("--only", options.only, "figure ids to make, comma-separated (fig2 ... fig15)")->delimiter(',');
  sub->add_flag("--force", options.force, "reuse an existing output folder");
  sub->add_flag("-q,--quiet", options.quiet, "print errors only");
  return sub;
}

}  // namespace swimcont::app

// Whole-continuation timings for docs/benchmarks.md: a plain timing
// program, since what is measured is a run of many steps, not a kernel.
//
//   continuation_bench case4 [--repeat R] [--solvers condensation,klu,umfpack]
//       the case-4 diagram of examples/case4_continue.yaml with the settings `swimcont
//       continue` gives it (the app's defaults): the symmetric branch over [0.085, 10] from
//       omega = 2 both ways, multipliers at every point, both pitchforks located, then the two
//       asymmetric branches born at each pitchfork (the second pitchfork's are already covered).
//       Time per branch and per step (an accepted continuation step; the location of special
//       points, user points and mesh adaptation are included in the time of the step that
//       triggered them).
//   continuation_bench ntst [--repeat R] [--solvers ...] [--ntst 10,25,50,100,200,400]
//       the symmetric case-4 branch from omega = 2 up to 10 (the upper pitchfork located) at
//       each NTST (NCOL 4): time per step.
//   continuation_bench links [--repeat R] [--solvers ...] [--links 3,6,12,24,48]
//       a symmetric branch of the N-link swimmer forced on joint 1 (case-8-like: A_1 = 1,
//       every k_i = 1, body link 1), 20 steps up from omega = 1 at NTST 50, NCOL 4: time per step.
//   continuation_bench optimise [--repeat R] [--ntst ...] [--links ...]
//       gait optimisation (continuation/gait_optimisation.hpp): the whole of
//       examples/case7_optimise.yaml (the fastest omega and psi of the six-link swimmer), time
//       per Ipopt iteration and per orbit solved; then one evaluation of the reduced objective
//       (the orbit re-solved by Newton plus the gradient from its sensitivities) against NTST,
//       the number of variables (1 to 4) and the number of links.
//   continuation_bench threads [--repeat R] [--ntst 50,200] [--links 12,24]
//       wall time per step with 1 and 2 threads, runs alternating, and the speed-up.
//   --threads T (any mode): threads of the runs (default 1).
//   --chain-ntst M, --chain-steps S (links, threads): the N-link branches' NTST (default 50) and
//       number of steps (default 20; 5 for N >= 24 in threads).
//   continuation_bench all   (everything above)
//
// Every measurement is repeated R times (default 5) and the minimum kept: the machine may be
// shared, and the minimum is the least disturbed run. Both wall time and process CPU time are
// printed. The start orbit (simulated transient and Newton) is not timed.
#include "bench/bench_options.hpp"
#include "continuation/continuation.hpp"
#include "continuation/gait_optimisation.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/starting_orbit.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace swimcont {
namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Clock {
  double wall = wall_seconds(), cpu = cpu_seconds();
};
struct Elapsed {
  double wall = std::numeric_limits<double>::infinity(), cpu = std::numeric_limits<double>::infinity();
  static Elapsed since(const Clock& c) { return {wall_seconds() - c.wall, cpu_seconds() - c.cpu}; }
  void keep_min(const Elapsed& e) {
    wall = std::min(wall, e.wall);
    cpu = std::min(cpu, e.cpu);
  }
};

using swimcont::bench::split;

std::unique_ptr<Model> load_swimmer(int links) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open("nlink"), {{"links", links}, {"body_link", links == 3 ? 0 : 1}});
}

// The settings `swimcont continue` derives for a swimmer from a config that gives only the
// parameter, range, scale and user points: ContinuationSettings{}, the defaults the command's
// option table reads, with the swimmer's default zeros and extrema.
int bench_threads = 1;  // --threads (1 by default: the CPU times above are single-threaded)
int chain_ntst = 50;    // --chain-ntst: the mesh of the N-link branches (links and threads modes)
int chain_steps = 0;    // --chain-steps: steps of the N-link branches (0: 20, and 5 for N >= 24 in threads)

ContinuationSettings app_defaults(double lower, double upper, bool log_scale, const std::string& solver) {
  ContinuationSettings s;
  s.threads = bench_threads;
  s.parameter = "omega";
  s.lower = lower;
  s.upper = upper;
  s.log_scale = log_scale;
  s.zero_observables = {"d", "delta_theta"};
  s.extremum_observables = {"d", "V_bar"};
  s.linear_solver = solver;
  return s;
}

// Per-branch bookkeeping from the progress callback.
struct BranchCount {
  int steps = 0;          // accepted continuation steps
  int located = 0;        // special points announced
  int iterations = 0;     // corrector iterations of the accepted steps
  double finished_wall = 0.0, finished_cpu = 0.0;
  std::string symmetry, stop_reason;
  int points = 0;
};

bool verbose = false;  // --verbose: one progress line per step on stderr

class Recorder {
 public:
  StepCallback callback() {
    return [this](const StepReport& r) {
      if (verbose && !r.finished)
        std::fprintf(stderr, "%d %d %s %.10g it %d ds %.3g\n", r.branch, r.step, r.special ? "special" : "step",
                     r.parameter, r.newton_iterations, r.ds);
      BranchCount& b = branches_[key(r.branch)];
      if (r.finished) {
        b.finished_wall = wall_seconds();
        b.finished_cpu = cpu_seconds();
        b.stop_reason = r.finished->stop_message;
        b.points = static_cast<int>(r.finished->points.size());
        b.symmetry = r.finished->symmetry == OrbitSymmetry::half_period ? "symmetric" : "full";
        return;
      }
      if (r.special) {
        ++b.located;
        return;
      }
      if (r.step > 0) {
        ++b.steps;
        b.iterations += r.newton_iterations;
      }
    };
  }
  // Branch ids restart in each ContinuationRun: the run's tag keeps them apart.
  void set_run(int tag) { run_ = tag; }
  const std::map<std::pair<int, int>, BranchCount>& branches() const { return branches_; }
  void clear() { branches_.clear(); }

 private:
  std::pair<int, int> key(int branch) const { return {run_, branch}; }
  int run_ = 0;
  std::map<std::pair<int, int>, BranchCount> branches_;
};

// --- Case 4 -------------------------------------------------------------------------------------

Eigen::VectorXd case4_parameters(const Model& model) {
  Eigen::VectorXd p = model.default_parameters();
  p[model.parameter_index("A_1")] = 0.5;
  p[model.parameter_index("A_2")] = 0.0;
  p[model.parameter_index("k_1")] = 0.01;
  p[model.parameter_index("k_2")] = 1.0;
  p[model.parameter_index("omega")] = 2.0;
  return p;
}

struct StartOrbit {
  std::shared_ptr<const CollocationSystem> system;
  Eigen::VectorXd u;
};

// As `swimcont continue` starts (start: {symmetric: true, transient_periods: 5}).
StartOrbit symmetric_start(const Model& model, const Eigen::VectorXd& p, int ntst, int transient) {
  auto system = std::make_shared<CollocationSystem>(model, CollocationMesh(ntst, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(model.state_dimension()), transient);
  NewtonOptions newton;
  newton.max_iterations = 40;
  if (!solve_collocation(*system, p, u, newton).converged) {
    std::fprintf(stderr, "the start orbit did not converge\n");
    std::exit(1);
  }
  return {system, u};
}

struct DiagramRun {
  Elapsed total;
  std::vector<std::pair<std::string, Elapsed>> branch_times;  // label, time
  std::vector<BranchCount> counts;
  std::vector<double> pitchforks;
};

DiagramRun case4_diagram(const Model& model, const StartOrbit& start, const std::string& solver) {
  const Eigen::VectorXd p = case4_parameters(model);
  ContinuationSettings settings = app_defaults(0.085, 10.0, true, solver);
  settings.user_points = {2.0};
  DiagramRun out;
  Recorder recorder;
  const Clock begin;
  std::vector<std::unique_ptr<ContinuationRun>> runs;
  int tag = 0;
  for (int direction : {+1, -1}) {
    recorder.set_run(tag++);
    runs.push_back(std::make_unique<ContinuationRun>(model, p, settings, recorder.callback()));
    runs.back()->trace(start.system, start.u, direction);
  }
  // Branch switching at every pitchfork, as `swimcont continue` does: a run that switches
  // knows the branches traced before (the app passes them as placeholders), so a pitchfork
  // where earlier asymmetric branches already ended is not switched at again.
  std::vector<Branch> traced;
  for (auto& run : runs)
    for (const auto& other : runs)
      if (other != run)
        for (const auto& sp : other->branches().front().special_points)
          if (sp.type == SpecialPointType::pitchfork) run->add_known_pitchfork(sp);
  for (size_t r = 0; r < runs.size(); ++r) {
    recorder.set_run(static_cast<int>(r));
    const std::vector<SpecialPoint> specials = runs[r]->branches().front().special_points;
    for (const auto& b : traced) runs[r]->branches().push_back(b);
    for (const auto& sp : specials)
      if (sp.type == SpecialPointType::pitchfork) {
        out.pitchforks.push_back(sp.point.p[model.frequency_parameter()]);
        for (int id : runs[r]->switch_at(sp))
          for (const auto& b : runs[r]->branches())
            if (b.id == id) traced.push_back(b);
      }
  }
  out.total = Elapsed::since(begin);
  double previous_wall = begin.wall, previous_cpu = begin.cpu;
  for (const auto& [key, count] : recorder.branches()) {
    (void)key;
    out.counts.push_back(count);
  }
  // Branches in the order they finished: each one's time is from the previous finish.
  std::vector<BranchCount> by_finish = out.counts;
  std::sort(by_finish.begin(), by_finish.end(), [](const auto& a, const auto& b) { return a.finished_wall < b.finished_wall; });
  out.counts = by_finish;
  for (const auto& c : by_finish) {
    out.branch_times.push_back({c.symmetry, {c.finished_wall - previous_wall, c.finished_cpu - previous_cpu}});
    previous_wall = c.finished_wall;
    previous_cpu = c.finished_cpu;
  }
  return out;
}

void bench_case4(const std::vector<std::string>& solvers, int repeat) {
  auto model = load_swimmer(3);
  const StartOrbit start = symmetric_start(*model, case4_parameters(*model), 50, 5);
  std::printf("## case 4 diagram (NTST 50 on the half period, NCOL 4; minimum of %d runs)\n\n", repeat);
  for (const auto& solver : solvers) {
    DiagramRun best;
    Elapsed total;
    std::vector<Elapsed> branch_best;
    for (int r = 0; r < repeat; ++r) {
      DiagramRun run = case4_diagram(*model, start, solver);
      total.keep_min(run.total);
      if (branch_best.size() < run.branch_times.size()) branch_best.resize(run.branch_times.size());
      for (size_t b = 0; b < run.branch_times.size(); ++b) branch_best[b].keep_min(run.branch_times[b].second);
      best = std::move(run);
    }
    std::printf("solver %s: whole diagram %.1f ms wall, %.1f ms CPU; pitchforks at omega =", solver.c_str(),
                1e3 * total.wall, 1e3 * total.cpu);
    for (double w : best.pitchforks) std::printf(" %.9f", w);
    int steps = 0;
    for (const auto& c : best.counts) steps += c.steps;
    std::printf("; %d steps, %.3f ms CPU per step\n", steps, 1e3 * total.cpu / steps);
    std::printf("| branch | formulation | points | steps | located | corrector its | CPU ms | CPU ms/step | stop |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (size_t b = 0; b < best.counts.size(); ++b) {
      const auto& c = best.counts[b];
      std::printf("| %zu | %s | %d | %d | %d | %d | %.1f | %.3f | %s |\n", b + 1, c.symmetry.c_str(), c.points, c.steps,
                  c.located, c.iterations, 1e3 * branch_best[b].cpu, 1e3 * branch_best[b].cpu / std::max(1, c.steps),
                  c.stop_reason.c_str());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

// --- NTST ---------------------------------------------------------------------------------------

// The fastest of `repeat` traces of one branch up from `start`; `steps` its accepted steps.
Elapsed time_one_branch(const Model& model, const Eigen::VectorXd& p, const ContinuationSettings& settings,
                        const StartOrbit& start, int repeat, int& steps) {
  Elapsed best;
  for (int r = 0; r < repeat; ++r) {
    Recorder recorder;
    const Clock begin;
    ContinuationRun run(model, p, settings, recorder.callback());
    run.trace(start.system, start.u, +1);
    best.keep_min(Elapsed::since(begin));
    steps = recorder.branches().begin()->second.steps;
  }
  return best;
}

void bench_ntst(const std::vector<std::string>& solvers, const std::vector<int>& meshes, int repeat) {
  auto model = load_swimmer(3);
  const Eigen::VectorXd p = case4_parameters(*model);
  std::printf("## time per step vs NTST: symmetric case-4 branch, omega 2 -> 10 (minimum of %d runs)\n\n", repeat);
  std::printf("| NTST | unknowns |");
  for (const auto& s : solvers) std::printf(" %s steps | %s CPU ms/step |", s.c_str(), s.c_str());
  std::printf("\n|---|---|");
  for (size_t i = 0; i < solvers.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  for (int ntst : meshes) {
    const StartOrbit start = symmetric_start(*model, p, ntst, 5);
    std::printf("| %d | %d |", ntst, start.system->size() + 1);
    for (const auto& solver : solvers) {
      ContinuationSettings settings = app_defaults(0.085, 10.0, true, solver);
      settings.mesh_tolerance = 0.0;  // this NTST throughout
      int steps = 0;
      const Elapsed best = time_one_branch(*model, p, settings, start, repeat, steps);
      std::printf(" %d | %.3f |", steps, 1e3 * best.cpu / steps);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("\n");
}

// --- Threads --------------------------------------------------------------------------------------

// Wall time per step with 1 and 2 threads, runs alternating (1, 2, 1, 2, ...): the case-4
// symmetric branch at each NTST (3 links), and the links bench's branch at NTST 50 for each N.
void bench_threads_speedup(const std::vector<int>& meshes, const std::vector<int>& links, int repeat) {
  std::printf("## wall ms per step with 1 and 2 threads, alternating runs (minimum of %d each)\n\n", repeat);
  std::printf("| case | unknowns | steps | 1 thread | 2 threads | speed-up |\n|---|---|---|---|---|---|\n");
  auto measure = [&](const std::string& name, const Model& model, const Eigen::VectorXd& p, ContinuationSettings settings,
                     const StartOrbit& start) {
    Elapsed best[2];
    int steps = 0;
    for (int r = 0; r < repeat; ++r)
      for (int t = 0; t < 2; ++t) {
        settings.threads = t + 1;
        best[t].keep_min(time_one_branch(model, p, settings, start, 1, steps));
      }
    std::printf("| %s | %d | %d | %.3f | %.3f | %.2f |\n", name.c_str(), start.system->size() + 1, steps,
                1e3 * best[0].wall / steps, 1e3 * best[1].wall / steps, best[0].wall / best[1].wall);
    std::fflush(stdout);
  };
  {
    auto model = load_swimmer(3);
    const Eigen::VectorXd p = case4_parameters(*model);
    for (int ntst : meshes) {
      const StartOrbit start = symmetric_start(*model, p, ntst, 5);
      ContinuationSettings settings = app_defaults(0.085, 10.0, true, "condensation");
      settings.mesh_tolerance = 0.0;
      measure("case 4, NTST " + std::to_string(ntst), *model, p, settings, start);
    }
  }
  for (int n_links : links) {
    auto model = load_swimmer(n_links);
    Eigen::VectorXd p = model->default_parameters();
    p[model->parameter_index("A_1")] = 1.0;
    p[model->parameter_index("omega")] = 1.0;
    const StartOrbit start = symmetric_start(*model, p, chain_ntst, 20);
    ContinuationSettings settings = app_defaults(0.05, 50.0, true, "condensation");
    settings.max_points = chain_steps > 0 ? chain_steps + 1 : n_links >= 24 ? 6 : 21;
    settings.mesh_tolerance = 0.0;
    measure("N = " + std::to_string(n_links) + ", NTST " + std::to_string(chain_ntst), *model, p, settings, start);
  }
  std::printf("\n");
}

// --- Number of links ----------------------------------------------------------------------------

void bench_links(const std::vector<std::string>& solvers, const std::vector<int>& links, int repeat) {
  std::printf("## time per step vs number of links: symmetric branch, A_1 = 1, k_i = 1, omega 1 -> up, "
              "%d steps, NTST %d, NCOL 4 (minimum of %d runs)\n\n", chain_steps > 0 ? chain_steps : 20, chain_ntst, repeat);
  std::printf("| N | states | unknowns |");
  for (const auto& s : solvers) std::printf(" %s CPU ms/step |", s.c_str());
  std::printf("\n|---|---|---|");
  for (size_t i = 0; i < solvers.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (int n_links : links) {
    auto model = load_swimmer(n_links);
    Eigen::VectorXd p = model->default_parameters();
    p[model->parameter_index("A_1")] = 1.0;
    p[model->parameter_index("omega")] = 1.0;
    const StartOrbit start = symmetric_start(*model, p, chain_ntst, 20);
    std::printf("| %d | %d | %d |", n_links, model->state_dimension(), start.system->size() + 1);
    for (const auto& solver : solvers) {
      ContinuationSettings settings = app_defaults(0.05, 50.0, true, solver);
      settings.max_points = chain_steps > 0 ? chain_steps + 1 : 21;
      settings.mesh_tolerance = 0.0;  // NTST fixed throughout
      int steps = 0;
      const int runs = n_links >= 24 ? std::min(repeat, 2) : repeat;  // the big ones take seconds
      const Elapsed best = time_one_branch(*model, p, settings, start, runs, steps);
      std::printf(" %.2f |", 1e3 * best.cpu / std::max(1, steps));
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("\n");
}


// Case 7's six-link swimmer (all joints forced, phase lag psi) at omega = 1, psi = 1.2 on half
// a period, as examples/case7_optimise.yaml starts.
struct Case7Start {
  std::unique_ptr<Model> model;
  Eigen::VectorXd p;
  std::shared_ptr<CollocationSystem> system;
  Eigen::VectorXd u;
};
Case7Start case7_start(int links, int ntst) {
  Case7Start c;
  c.model = load_swimmer(links);
  c.p = c.model->default_parameters();
  for (int j = 1; j < links; ++j) c.p[c.model->parameter_index("A_" + std::to_string(j))] = 1.0;
  c.p[c.model->parameter_index("omega")] = 1.0;
  c.p[c.model->parameter_index("psi")] = 1.2;
  c.system = std::make_shared<CollocationSystem>(*c.model, CollocationMesh(ntst, 4, 0.5), OrbitSymmetry::half_period);
  c.u = orbit_from_initial_state(*c.system, c.p, Eigen::VectorXd::Zero(c.model->state_dimension()), 30);
  if (!solve_collocation(*c.system, c.p, c.u).converged) throw Error("case 7: no start orbit");
  return c;
}

// One reduced-objective evaluation at a point next to the converged start (so that Newton
// does real work, as at an Ipopt trial point): min over `repeat` of the CPU time.
double time_reduced_objective(const Case7Start& c, const std::vector<int>& variables, int repeat) {
  Elapsed best;
  for (int r = 0; r < repeat; ++r) {
    Eigen::VectorXd q = c.p, u = c.u;
    q[c.model->parameter_index("omega")] += 1e-3;
    const Clock clock;
    (void)reduced_objective(*c.system, u, q, variables, "V_bar");
    best.keep_min(Elapsed::since(clock));
  }
  return best.cpu;
}

void bench_optimise(const std::vector<int>& meshes, const std::vector<int>& links, int repeat) {
  std::printf("\n== gait optimisation: examples/case7_optimise.yaml (max |V_bar| over omega in [0.2, 40], psi in [0, pi])\n");
  {
    const Case7Start c = case7_start(6, 30);
    GaitOptimisationProblem problem;
    problem.objective = "V_bar";
    problem.absolute = true;
    problem.variables = {{"omega", 0.2, 40.0}, {"psi", 0.0, 3.141592653589793}};
    Elapsed best;
    GaitOptimum result;
    for (int r = 0; r < repeat; ++r) {
      const Clock clock;
      result = optimise_gait(c.system, c.u, c.p, problem, {});
      best.keep_min(Elapsed::since(clock));
    }
    std::printf("%s: omega = %.8g, psi = %.8g, V_bar = %.10g; %d iterations, %d orbits solved, final NTST %d\n",
                to_string(result.termination), result.variables[0], result.variables[1], result.objective, result.iterations,
                result.orbits_solved, result.system->mesh().ntst());
    std::printf("whole run %.3f s CPU (%.3f s wall); %.2f ms per iteration, %.2f ms per orbit solved\n", best.cpu,
                best.wall, 1e3 * best.cpu / result.iterations, 1e3 * best.cpu / result.orbits_solved);
  }
  std::printf("\n-- one reduced-objective evaluation (Newton re-solve + sensitivities + gradient), 2 variables, 6 links\n");
  std::printf("%6s %12s %14s\n", "NTST", "ms", "us / interval");
  for (int ntst : meshes) {
    const Case7Start c = case7_start(6, ntst);
    const double t = time_reduced_objective(c, {c.model->parameter_index("omega"), c.model->parameter_index("psi")}, repeat);
    std::printf("%6d %12.3f %14.2f\n", ntst, 1e3 * t, 1e6 * t / ntst);
  }
  std::printf("\n-- the same against the number of variables (NTST 30, 6 links)\n%10s %12s\n", "variables", "ms");
  {
    const Case7Start c = case7_start(6, 30);
    std::vector<int> variables;
    for (const char* name : {"omega", "psi", "A_1", "k_1"}) {
      variables.push_back(c.model->parameter_index(name));
      std::printf("%10zu %12.3f\n", variables.size(), 1e3 * time_reduced_objective(c, variables, repeat));
    }
  }
  std::printf("\n-- the same against the number of links (NTST 30, 2 variables)\n%6s %8s %12s\n", "links", "states", "ms");
  for (int n : links) {
    const Case7Start c = case7_start(n, 30);
    const double t = time_reduced_objective(c, {c.model->parameter_index("omega"), c.model->parameter_index("psi")}, repeat);
    std::printf("%6d %8d %12.3f\n", n, n - 1, 1e3 * t);
  }
}
}  // namespace
}  // namespace swimcont

int main(int argc, char** argv) {
  using namespace swimcont;
  std::string what = argc > 1 ? argv[1] : "all";
  int repeat = 5;
  std::vector<std::string> solvers{"condensation", "klu", "umfpack"};
  std::vector<int> meshes{10, 25, 50, 100, 200, 400}, links{3, 6, 12, 24, 48};
  bool meshes_given = false, links_given = false;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--verbose") verbose = value != "0";
    else if (key == "--repeat") repeat = std::atoi(value.c_str());
    else if (key == "--solvers") solvers = split(value);
    else if (key == "--threads") bench_threads = std::atoi(value.c_str());
    else if (key == "--chain-ntst") chain_ntst = std::atoi(value.c_str());
    else if (key == "--chain-steps") chain_steps = std::atoi(value.c_str());
    else if (key == "--ntst" || key == "--links") {
      std::vector<int> list;
      for (const auto& v : split(value)) list.push_back(std::atoi(v.c_str()));
      (key == "--ntst" ? meshes : links) = list;
      (key == "--ntst" ? meshes_given : links_given) = true;
    } else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  try {
    if (what == "case4" || what == "all") bench_case4(solvers, repeat);
    if (what == "ntst" || what == "all") bench_ntst(solvers, meshes, repeat);
    if (what == "links" || what == "all") bench_links(solvers, links, repeat);
    if (what == "threads")
      bench_threads_speedup(meshes_given ? meshes : std::vector<int>{50, 200},
                            links_given ? links : std::vector<int>{12, 24}, repeat);
    if (what == "optimise" || what == "all")
      bench_optimise(meshes_given ? meshes : std::vector<int>{25, 50, 100, 200},
                     links_given ? links : std::vector<int>{3, 6, 12, 24}, repeat);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

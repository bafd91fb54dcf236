// The Newton work of whole `swimcont continue` jobs, for docs/benchmarks.md (issue 13: the
// predictor, the step control and the corrector's convergence test):
//
//   newton_bench [--json FILE] [--repeat R] [JOB.yaml ...]
//       runs each job in this process as `swimcont continue JOB --output TMP --force --quiet
//       --threads 1` (default: every examples/*_continue.yaml and bench/case4_same_job_as_auto.yaml)
//       and prints per job: the accepted steps (rows of branches.csv that are steps or branch
//       ends), the Newton iterations of those rows, all Newton iterations of the run (location
//       trials, user points, range ends, mesh moves and starts included: corrector_counts()),
//       the special points by type, and the process CPU time (minimum of R runs, default 3).
//       Then per job the iterations by use (CorrectionUse: start, step, mesh, the location of each
//       kind of special point, user points, range ends, other), for the locations with their
//       count, their trial points and the failed corrector calls.
//       --json writes the same with every special point (branch, type, observable, parameter),
//       for bench/compare_newton.py, which sets two builds' files side by side.
//
// Plugins: the build's (SWIMCONT_PLUGIN_PATH, unless set already).
#include "apps/command.hpp"
#include "continuation/continuation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

struct JobResult {
  std::string job;
  int exit_status = 0;
  int steps = 0, step_iterations = 0;
  long corrections = 0, iterations = 0;
  struct Use {
    long corrections = 0, iterations = 0, failures = 0, locations = 0, trials = 0;
  };
  Use by_use[swimcont::kCorrectionUses];
  double cpu = std::numeric_limits<double>::infinity();
  std::map<std::string, int> counts;
  json specials = json::array();
};

// Steps and their iterations from branches.csv: rows of type "" (a step) or "end".
void read_branches(const fs::path& file, JobResult& r) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return;
  const std::vector<std::string> header = csv_cells(line);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t type = column("type"), its = column("newton_iterations");
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = csv_cells(line);
    if (cells.size() <= std::max(type, its)) continue;
    if (cells[type].empty() || cells[type] == "end") {
      ++r.steps;
      r.step_iterations += std::stoi(cells[its]);
    }
  }
}

JobResult run_job(const std::string& job, const fs::path& out, int repeat) {
  JobResult r;
  r.job = job;
  for (int i = 0; i < repeat; ++i) {
    const std::string output = out.string();
    const char* argv[] = {"swimcont", "continue", job.c_str(), "--output", output.c_str(),
                          "--force",  "--quiet",  "--threads", "1"};
    swimcont::CorrectorCounts& counts = swimcont::corrector_counts();
    const long c0 = counts.corrections.load(), i0 = counts.iterations.load();
    JobResult::Use u0[swimcont::kCorrectionUses];
    for (int k = 0; k < swimcont::kCorrectionUses; ++k)
      u0[k] = {counts.by_use[k].corrections.load(), counts.by_use[k].iterations.load(),
               counts.by_use[k].failures.load(), counts.by_use[k].locations.load(), counts.by_use[k].trials.load()};
    const double t0 = cpu_seconds();
    r.exit_status = swimcont::app::swimcont_main(static_cast<int>(std::size(argv)), argv);
    r.cpu = std::min(r.cpu, cpu_seconds() - t0);
    r.corrections = counts.corrections.load() - c0;
    r.iterations = counts.iterations.load() - i0;
    for (int k = 0; k < swimcont::kCorrectionUses; ++k)
      r.by_use[k] = {counts.by_use[k].corrections.load() - u0[k].corrections,
                     counts.by_use[k].iterations.load() - u0[k].iterations,
                     counts.by_use[k].failures.load() - u0[k].failures,
                     counts.by_use[k].locations.load() - u0[k].locations,
                     counts.by_use[k].trials.load() - u0[k].trials};
  }
  read_branches(out / "branches.csv", r);
  std::ifstream in(out / "special_points.json");
  if (in) {
    const json specials = json::parse(in);
    for (const json& s : specials) {
      json row;
      row["branch"] = s.value("branch", 0);
      row["type"] = s.value("type", "");
      row["observable"] = s.value("observable", "");
      const json& p = s.at("parameters");
      row["parameter"] = p.begin().value();
      r.specials.push_back(row);
      ++r.counts[row["type"].get<std::string>()];
    }
  }
  return r;
}

std::string count_text(const std::map<std::string, int>& counts) {
  std::string text;
  for (const auto& [type, n] : counts) {
    if (!text.empty()) text += ", ";
    text += std::to_string(n);
    text += ' ';
    text += type;
  }
  return text;
}

// Per job, the iterations by what the corrector was called for (CorrectionUse); for the
// locations "iterations: locations / trials / failed corrector calls".
void print_uses(const std::vector<JobResult>& results) {
  using swimcont::CorrectionUse;
  const CorrectionUse columns[] = {CorrectionUse::start,     CorrectionUse::step,      CorrectionUse::mesh,
                                   CorrectionUse::fold,      CorrectionUse::branch,    CorrectionUse::doubling,
                                   CorrectionUse::torus,     CorrectionUse::zero,      CorrectionUse::extremum,
                                   CorrectionUse::user,      CorrectionUse::range_end, CorrectionUse::other};
  std::printf("\n| job |");
  for (CorrectionUse c : columns) std::printf(" %s |", swimcont::to_string(c));
  std::printf("\n|---|");
  for (size_t i = 0; i < std::size(columns); ++i) std::printf("---|");
  std::printf("\n");
  JobResult::Use total[swimcont::kCorrectionUses];
  for (const JobResult& r : results) {
    std::printf("| %s |", fs::path(r.job).stem().string().c_str());
    for (CorrectionUse c : columns) {
      const JobResult::Use& u = r.by_use[static_cast<int>(c)];
      JobResult::Use& t = total[static_cast<int>(c)];
      t.corrections += u.corrections, t.iterations += u.iterations, t.failures += u.failures;
      t.locations += u.locations, t.trials += u.trials;
      if (u.locations > 0) std::printf(" %ld: %ld / %ld / %ld |", u.iterations, u.locations, u.trials, u.failures);
      else std::printf(" %ld |", u.iterations);
    }
    std::printf("\n");
  }
  std::printf("| all |");
  for (CorrectionUse c : columns) {
    const JobResult::Use& u = total[static_cast<int>(c)];
    if (u.locations > 0) std::printf(" %ld: %ld / %ld / %ld |", u.iterations, u.locations, u.trials, u.failures);
    else std::printf(" %ld |", u.iterations);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_file;
  int repeat = 3;
  std::vector<std::string> jobs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) json_file = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else jobs.push_back(a);
  }
  setenv("SWIMCONT_PLUGIN_PATH", SWIMCONT_BUILD_PLUGIN_DIR, 0);  // the build's plugins, unless set
  const fs::path source(SWIMCONT_SOURCE_DIR);
  if (jobs.empty()) {
    for (const auto& e : fs::directory_iterator(source / "examples"))
      if (e.path().filename().string().ends_with("_continue.yaml")) jobs.push_back(e.path().string());
    std::sort(jobs.begin(), jobs.end());
    jobs.push_back((source / "bench" / "case4_same_job_as_auto.yaml").string());
  }
  const fs::path out = fs::temp_directory_path() / ("newton_bench_" + std::to_string(::getpid()));
  json all = json::array();
  std::vector<JobResult> results;
  std::printf("| job | steps | iterations of the steps | all iterations (corrections) | special points | CPU s |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const std::string& job : jobs) {
    const JobResult r = run_job(job, out, repeat);
    std::printf("| %s | %d | %d | %ld (%ld) | %s | %.3f |%s\n", fs::path(job).stem().string().c_str(), r.steps,
                r.step_iterations, r.iterations, r.corrections, count_text(r.counts).c_str(), r.cpu,
                r.exit_status == 0 ? "" : (" exit " + std::to_string(r.exit_status)).c_str());
    std::fflush(stdout);
    json uses = json::object();
    for (int k = 0; k < swimcont::kCorrectionUses; ++k) {
      const JobResult::Use& u = r.by_use[k];
      if (u.corrections == 0 && u.locations == 0) continue;
      uses[swimcont::to_string(static_cast<swimcont::CorrectionUse>(k))] = {
          {"corrections", u.corrections}, {"iterations", u.iterations}, {"failures", u.failures},
          {"locations", u.locations},     {"trials", u.trials}};
    }
    results.push_back(r);
    all.push_back({{"job", fs::path(job).stem().string()},
                   {"exit_status", r.exit_status},
                   {"steps", r.steps},
                   {"step_iterations", r.step_iterations},
                   {"iterations", r.iterations},
                   {"corrections", r.corrections},
                   {"cpu", r.cpu},
                   {"specials", r.specials},
                   {"by_use", uses}});
  }
  print_uses(results);
  fs::remove_all(out);
  if (!json_file.empty()) std::ofstream(json_file) << all.dump(1) << '\n';
  return 0;
}

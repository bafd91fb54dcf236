// `swimcont sweep` end to end (docs/user-guide.md, "swimcont sweep"): bad input gets one error at
// FILE:LINE and exit 2 with no folder; a failing cell is recorded with its typed reason and the
// sweep goes on; --jobs 1 and --jobs 3 give the same cells.csv (also on a small nlink grid); an
// interrupted sweep resumes to the table of an uninterrupted one; the MPI build under
// `mpirun --oversubscribe -n 3` gives the threaded run's table.
#include "apps/folder_lock.hpp"
#include "cli_helpers.hpp"

#include <signal.h>

#include <cstdlib>

namespace swimcont_test {
namespace {

const std::string kDuffingModel = "model:\n  plugin: duffing\n  parameters: {omega: 1.0, c: 0.2, k: 1.0, b: 0.1, A: 0.5}\n";

// Folds of the Duffing frequency response, one continuation in omega per A (about 0.3 s a cell).
const std::string kFolds = kDuffingModel +
                           "sweep:\n  job: continue\n  values: {A: [0.5, 1.0, 2.0]}\n"
                           "continue:\n  parameter: omega\n  range: [0.5, 3.0]\n  start: {transient_periods: 30}\n"
                           "  mesh: {ntst: 40, ncol: 4}\noutput: out\n";

class SweepCli : public CliTest {
 protected:
  std::vector<std::vector<std::string>> table(const fs::path& folder) const {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(read_file(dir_ / folder / "cells.csv"));
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::string cell;
      std::istringstream l(line);
      while (std::getline(l, cell, ',')) cells.push_back(cell);
      if (!line.empty() && line.back() == ',') cells.emplace_back();
      rows.push_back(cells);
    }
    return rows;
  }
  std::string column(const std::vector<std::vector<std::string>>& rows, size_t row, const std::string& name) const {
    const auto& header = rows.at(0);
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return it == header.end() ? "" : rows.at(row).at(static_cast<size_t>(it - header.begin()));
  }
  // Runs `swimcont args` (a sweep of the test plugin gated_duffing, models/gated_duffing) and
  // interrupts it inside its first cell with A > gate_above: that cell's evaluations wait for a
  // gate file, the test signals the run while it waits, sees the signal received, then opens the
  // gate. The cell runs to its end and the sweep stops, however fast its cells are.
  RunResult interrupt_at_the_gate(const std::vector<std::string>& args) const {
    const fs::path gate = dir_ / "gate";
    fs::remove(gate);
    fs::remove(dir_ / "gate.waiting");
    const pid_t pid = start(args, {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}, {"SWIMCONT_TEST_GATE", gate.string()}});
    EXPECT_TRUE(wait_for_file(dir_ / "gate.waiting", 60)) << "the run never reached the gate";
    EXPECT_EQ(::kill(pid, SIGINT), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!contains(read_file(dir_ / ".stderr"), "interrupt received") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::ofstream(gate).put('\n');
    return finish(pid);
  }
};

// The sweep of kFolds on the test plugin gated_duffing: cells with A > 0.75 wait at its gate when
// SWIMCONT_TEST_GATE names a file (and never otherwise).
std::string gated(std::string config) {
  config.replace(config.find("plugin: duffing"), 15, "plugin: gated_duffing");
  config.replace(config.find("A: 0.5}"), 7, "A: 0.5, gate_above: 0.75}");
  return config;
}

TEST_F(SweepCli, BadInputGetsOneErrorAtItsKey) {
  struct Case {
    std::string sweep, location, problem;
  };
  const std::vector<Case> cases = {
      {"sweep:\n  job: orbit\n  linear: {omgea: [0.5, 2, 3]}\n", "case.yaml:6:12: key 'sweep.linear.omgea'",
       "did you mean 'omega'"},
      {"sweep:\n  job: orbit\n  linear: {omega: [0.5, 2, 0]}\n", "case.yaml:6:19: key 'sweep.linear.omega'",
       "count of at least 1"},
      {"sweep:\n  job: orbit\n  log: {omega: [2, 0.5, 3]}\n", "case.yaml:6:16: key 'sweep.log.omega'", "is empty"},
      {"sweep:\n  job: orbit\n  values: {A: []}\n", "case.yaml:6:15: key 'sweep.values.A'", "empty list"},
      {"sweep:\n  job: orbit\n  linear: {omega: [0.5, 2, 100], A: [0.1, 1, 200]}\n  max_cells: 1000\n",
       "case.yaml:7:14: key 'sweep.max_cells'", "20000 cells"},
      {"sweep:\n  job: continue\n  values: {omega: [1, 2]}\ncontinue:\n  parameter: omega\n  range: [0.5, 3]\n",
       "case.yaml:8:14: key 'continue.parameter'", "is an outer parameter"},
      {"sweep:\n  job: orbit\n  values: {A: [1]}\nsimulate:\n  periods: 3\n", "case.yaml:8:3: key 'simulate'",
       "not used: sweep.job is orbit"},
      {"sweep:\n  job: orbits\n  values: {A: [1]}\n", "case.yaml:5:8: key 'sweep.job'", "one of"},
      {"sweep:\n  job: simulate\n  values: {A: [1]}\n  warm_start: true\nsimulate:\n  periods: 3\n",
       "case.yaml:7:15: key 'sweep.warm_start'", "warm starts are for orbit, continue and optimise"},
      {"sweep:\n  job: orbit\n  values: {A: [1]}\n  warm_start_max_step: 0\n", "case.yaml:7:24: key 'sweep.warm_start_max_step'",
       "greater than"},
  };
  for (const Case& c : cases) {
    write("case.yaml", kDuffingModel + c.sweep + "output: out\n");
    const RunResult r = run({"sweep", "case.yaml"});
    SCOPED_TRACE(c.sweep);
    expect_one_config_error(r, 2, c.location, c.problem, dir_ / "out");
  }
}

// --explain with the file: the other jobs' sections need not give their required keys.
TEST_F(SweepCli, ExplainWithTheFileListsTheModel) {
  write("case.yaml", kDuffingModel + "sweep:\n  job: orbit\n  values: {A: [0.5]}\noutput: out\n");
  const RunResult r = run({"sweep", "case.yaml", "--explain"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "sweep.linear")) << r.out;
  EXPECT_TRUE(contains(r.out, "duffing")) << r.out;
}

TEST_F(SweepCli, MoreCellsThanTheLimitRunWithForce) {
  write("case.yaml", kDuffingModel + "sweep:\n  job: orbit\n  values: {A: [0.5, 1, 2]}\n  max_cells: 2\noutput: out\n");
  EXPECT_EQ(run({"sweep", "case.yaml"}).status, 2);
  const RunResult r = run({"sweep", "case.yaml", "--force", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(table("out").size(), 4u);  // header and three cells
}

// The refusal of a large grid says how long it would take: its first cell is timed.
TEST_F(SweepCli, ALargeGridIsRefusedWithItsEstimatedTime) {
  write("case.yaml", kDuffingModel + "sweep:\n  job: orbit\n  linear: {A: [0.5, 2, 30], c: [0.1, 0.3, 40]}\n  max_cells: 1000\n"
                                     "orbit:\n  start: {transient_periods: 10}\noutput: out\n");
  const RunResult r = run({"sweep", "case.yaml", "--jobs", "2"});
  expect_one_config_error(r, 2, "case.yaml:7:14: key 'sweep.max_cells'", "the grid has 1200 cells", dir_ / "out");
  EXPECT_TRUE(contains(r.err, "its first cell took")) << r.err;
  EXPECT_TRUE(contains(r.err, "on 2 worker(s)")) << r.err;
  EXPECT_TRUE(contains(r.err, "--force")) << r.err;
}

TEST_F(SweepCli, AFolderInUseIsRefused) {
  write("case.yaml", kDuffingModel + "sweep:\n  job: orbit\n  values: {A: [0.5]}\noutput: out\n");
  fs::create_directories(dir_ / "out");
  const auto lock = swimcont::app::FolderLock::acquire(dir_ / "out");
  const RunResult r = run({"sweep", "case.yaml", "--force"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "error:")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "cells.csv"));
}

// A model that cannot be evaluated above omega = 1.5: that cell fails with model_error, the
// others complete, the sweep's status is still 0 and the manifest counts the failure.
TEST_F(SweepCli, AFailingCellIsRecordedAndTheSweepGoesOn) {
  write("case.yaml",
        "model:\n  plugin: failing_oscillator\n  parameters: {fail_above: 1.5}\n"
        "sweep:\n  job: orbit\n  values: {omega: [0.5, 1.0, 2.0]}\norbit:\n  start: {transient_periods: 10}\noutput: out\n");
  const RunResult r = run({"sweep", "case.yaml", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = table("out");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(column(rows, 1, "status"), "completed");
  EXPECT_EQ(column(rows, 2, "status"), "completed");
  EXPECT_EQ(column(rows, 3, "status"), "failed");
  EXPECT_EQ(column(rows, 3, "failure"), "model_error");
  EXPECT_EQ(column(rows, 3, "period"), "nan");
  // The linear oscillator's orbit has period 2 pi / omega.
  EXPECT_NEAR(std::stod(column(rows, 1, "period")), 2 * M_PI / 0.5, 1e-9);
  const auto summary = read_json(dir_ / "out" / "cells" / "2" / "summary.json");
  EXPECT_EQ(summary["failure"], "model_error");
  EXPECT_TRUE(contains(summary["message"].get<std::string>(), "cannot be evaluated")) << summary.dump();
  const auto manifest = read_json(dir_ / "out" / "manifest.json");
  EXPECT_EQ(manifest["status"], "completed");
  EXPECT_EQ(manifest["sweep"]["failed"], 1);
  EXPECT_EQ(manifest["sweep"]["finished"], 3);
}

// The simulate job on the linear oscillator x'' + c x' + k x = A cos(omega t): each cell's last
// period has the steady amplitude A / sqrt((k - omega^2)^2 + (c omega)^2), zipped over (omega, A).
TEST_F(SweepCli, SimulateCellsGiveTheSteadyAmplitude) {
  write("case.yaml",
        "model:\n  plugin: linear_oscillator\n  parameters: {c: 0.3, k: 2.0}\n"
        "sweep:\n  job: simulate\n  values: {omega: [0.5, 1.0, 2.0], A: [1.0, 0.5, 2.0]}\n  combine: zip\n"
        "simulate:\n  periods: 400\n  tolerance: 1e-10\noutput: out\n");
  const RunResult r = run({"sweep", "case.yaml", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = table("out");
  ASSERT_EQ(rows.size(), 4u);
  const double omegas[] = {0.5, 1.0, 2.0}, amplitudes[] = {1.0, 0.5, 2.0};
  for (size_t i = 0; i < 3; ++i) {
    const double w = omegas[i], expected = amplitudes[i] / std::hypot(2.0 - w * w, 0.3 * w);
    EXPECT_EQ(column(rows, i + 1, "converged"), "1");
    // The amplitude of the sampled period (max - min) / 2: within 1e-6 of the analytic one.
    EXPECT_NEAR(std::stod(column(rows, i + 1, "amplitude_x")), expected, 1e-6 * expected) << "omega " << w;
  }
}

TEST_F(SweepCli, OneThreadAndThreeGiveTheSameTable) {
  write("case.yaml", kFolds);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "one"}).status, 0);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "3", "-q", "-o", "three"}).status, 0);
  EXPECT_EQ(read_file(dir_ / "one" / "cells.csv"), read_file(dir_ / "three" / "cells.csv"));
  const auto rows = table("one");
  ASSERT_EQ(rows.size(), 4u);
  // A hardening Duffing oscillator: no fold at A = 0.5, two (the hysteresis loop) at A = 1 and 2,
  // moving to higher omega with A (within the range [0.5, 3]).
  EXPECT_EQ(column(rows, 1, "folds"), "0");
  for (size_t row : {2u, 3u}) {
    EXPECT_EQ(column(rows, row, "folds"), "2");
    const std::string folds = column(rows, row, "fold_omega");
    const double first = std::stod(folds.substr(0, folds.find(';'))), second = std::stod(folds.substr(folds.find(';') + 1));
    EXPECT_GT(first, 1.0);
    EXPECT_LT(first, second);
    EXPECT_LT(second, 3.0);
  }
  EXPECT_GT(std::stod(column(rows, 3, "fold_omega")), std::stod(column(rows, 2, "fold_omega")));
  EXPECT_EQ(run({"sweep", "case.yaml", "--jobs", "0", "-o", "zero"}).status, 2);
}

// A small grid of the three-link swimmer (case 4's model): the per-shape caches of each worker's
// model do not change a number.
TEST_F(SweepCli, NlinkGridIsTheSameOnOneThreadAndTwo) {
  write("case.yaml",
        "model:\n  plugin: nlink\n  options: {links: 3}\n"
        "  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}\n"
        "sweep:\n  job: orbit\n  log: {omega: [0.5, 4, 2]}\n  values: {k_1: [0.01, 0.1]}\n"
        "orbit:\n  start: {transient_periods: 5, symmetric: 'true'}\n  mesh: {ntst: 30}\noutput: out\n");
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "one"}).status, 0);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "2", "-q", "-o", "two"}).status, 0);
  EXPECT_EQ(read_file(dir_ / "one" / "cells.csv"), read_file(dir_ / "two" / "cells.csv"));
  const auto rows = table("one");
  ASSERT_EQ(rows.size(), 5u);
  for (size_t row = 1; row < rows.size(); ++row) {
    EXPECT_EQ(column(rows, row, "status"), "completed");
    EXPECT_EQ(column(rows, row, "symmetric"), "1");
    EXPECT_NE(column(rows, row, "V_bar"), "nan");
  }
}

TEST_F(SweepCli, AnInterruptedSweepResumesToTheSameTable) {
  write("case.yaml", gated(kFolds));
  const Environment plugins = {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}};
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "whole"}, plugins).status, 0);
  // Interrupted in the second cell (A = 1): it is finished, the third is not run.
  const RunResult stopped = interrupt_at_the_gate({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "part"});
  EXPECT_EQ(stopped.status, 130) << stopped.err;
  const auto manifest = read_json(dir_ / "part" / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_EQ(manifest["sweep"]["finished"].get<long>(), 2);
  EXPECT_TRUE(contains(read_file(dir_ / "part" / "cells.csv"), "not_run"));
  const RunResult resumed = run({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "part", "--resume"}, plugins);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(read_file(dir_ / "part" / "cells.csv"), read_file(dir_ / "whole" / "cells.csv"));
  EXPECT_EQ(read_json(dir_ / "part" / "manifest.json")["status"], "completed");
  // Another file is not this sweep's.
  std::string other = gated(kFolds);
  other.replace(other.find("[0.5, 1.0, 2.0]"), 15, "[0.5, 1.0]");
  write("other.yaml", other);
  EXPECT_EQ(run({"sweep", "other.yaml", "-q", "-o", "part", "--resume"}, plugins).status, 2);
}

TEST_F(SweepCli, MpiRanksGiveTheThreadedTable) {
#ifndef SWIMCONT_MPI_EXECUTABLE
  GTEST_SKIP() << "built without MPI (swimcont_mpi)";
#else
  write("case.yaml", kFolds);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "2", "-q", "-o", "threads"}).status, 0);
  const std::string command = "cd " + dir_.string() +
                              " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                              SWIMCONT_MPIEXEC + " --oversubscribe -n 3 " + SWIMCONT_MPI_EXECUTABLE +
                              " sweep case.yaml -q -o ranks > mpi.log 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << read_file(dir_ / "mpi.log");
  EXPECT_EQ(read_file(dir_ / "threads" / "cells.csv"), read_file(dir_ / "ranks" / "cells.csv"));
  EXPECT_EQ(read_json(dir_ / "ranks" / "manifest.json")["sweep"]["mpi_ranks"], 3);
  // Rank 0 only coordinating (--jobs 0): the two other ranks run every cell.
  std::string coordinating = command;
  coordinating.replace(coordinating.find("-o ranks"), 8, "--jobs 0 -o coordinated");
  ASSERT_EQ(std::system(coordinating.c_str()), 0) << read_file(dir_ / "mpi.log");
  EXPECT_EQ(read_file(dir_ / "threads" / "cells.csv"), read_file(dir_ / "coordinated" / "cells.csv"));
  // Optimise cells (Ipopt with the sequential MUMPS, whose MPI stubs the MPI build links after
  // Open MPI) on the ranks: the resonance per A, as on threads.
  fs::copy_file(fs::path(SWIMCONT_SOURCE_DIR) / "examples" / "sweeps" / "duffing_resonance_optimise.yaml", dir_ / "opt.yaml");
  ASSERT_EQ(run({"sweep", "opt.yaml", "--jobs", "2", "-q", "-o", "opt_threads"}).status, 0);
  std::string optimise = command;
  optimise.replace(optimise.find("case.yaml -q -o ranks"), 21, "opt.yaml -q -o opt_ranks");
  ASSERT_EQ(std::system(optimise.c_str()), 0) << read_file(dir_ / "mpi.log");
  EXPECT_EQ(read_file(dir_ / "opt_threads" / "cells.csv"), read_file(dir_ / "opt_ranks" / "cells.csv"));
  const auto rows = table("opt_ranks");
  ASSERT_EQ(rows.size(), 3u);
  // A hardening spring: the resonance above omega = sqrt(k) = 1, higher for the larger A.
  EXPECT_EQ(column(rows, 1, "converged"), "1");
  EXPECT_GT(std::stod(column(rows, 1, "omega")), 1.0);
  EXPECT_GT(std::stod(column(rows, 2, "omega")), std::stod(column(rows, 1, "omega")));
  // The threaded binary under a launcher of several processes refuses, with the way out.
  const RunResult r = run({"sweep", "case.yaml", "-o", "refused"}, {{"OMPI_COMM_WORLD_SIZE", "3"}});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "swimcont_mpi")) << r.err;
#endif
}

// Warm starts (sweep.warm_start): each cell after the first of its row starts from its
// predecessor's orbit, so the table is the same on one thread, two, three MPI ranks and after an
// interrupted sweep resumes (docs/user-guide.md, "Warm starts").
TEST_F(SweepCli, WarmStartsGiveOneTableOnThreadsRanksAndAResume) {
  std::string config = gated(kFolds);
  const std::string values = "values: {A: [0.5, 1.0, 2.0]}";
  config.replace(config.find(values), values.size(), "values: {c: [0.2, 0.22], A: [0.5, 1.0, 2.0]}\n  warm_start: true");
  write("case.yaml", config);
  const Environment plugins = {{"SWIMCONT_PLUGIN_PATH", test_plugin_dir().string()}};
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "one"}, plugins).status, 0);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "2", "-q", "-o", "two"}, plugins).status, 0);
  const std::string one = read_file(dir_ / "one" / "cells.csv");
  EXPECT_EQ(one, read_file(dir_ / "two" / "cells.csv"));
  const auto rows = table("one");
  ASSERT_EQ(rows.size(), 7u);
  for (size_t row = 1; row < rows.size(); ++row) {
    EXPECT_EQ(column(rows, row, "status"), "completed");
    // The first cell of each row (A = 0.5) has no predecessor; the others start warm.
    EXPECT_EQ(column(rows, row, "start"), (row - 1) % 3 == 0 ? "cold" : "warm") << "row " << row;
  }
  // The same hysteresis as the cold starts find: two folds at A = 1.
  EXPECT_EQ(column(rows, 2, "folds"), "2");
  // Interrupted inside a row, in its second cell (A = 1): the resumed third cell starts warm from
  // the saved second.
  ASSERT_EQ(interrupt_at_the_gate({"sweep", "case.yaml", "--jobs", "1", "-q", "-o", "part"}).status, 130);
  EXPECT_EQ(read_json(dir_ / "part" / "manifest.json")["sweep"]["finished"].get<long>(), 2);
  ASSERT_EQ(run({"sweep", "case.yaml", "--jobs", "2", "-q", "-o", "part", "--resume"}, plugins).status, 0);
  EXPECT_EQ(one, read_file(dir_ / "part" / "cells.csv"));
#ifdef SWIMCONT_MPI_EXECUTABLE
  const std::string command = "cd " + dir_.string() + " && SWIMCONT_PLUGIN_PATH=" + test_plugin_dir().string() +
                              " OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 " +
                              SWIMCONT_MPIEXEC + " --oversubscribe -x SWIMCONT_PLUGIN_PATH -n 3 " + SWIMCONT_MPI_EXECUTABLE +
                              " sweep case.yaml -q --jobs 0 -o ranks > mpi.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir_ / "mpi.log");
  EXPECT_EQ(one, read_file(dir_ / "ranks" / "cells.csv"));
#endif
}

}  // namespace
}  // namespace swimcont_test

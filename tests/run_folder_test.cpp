// The promises of docs/reliability.md about output folders, manifests, signals and small input
// mistakes, through the real binary: one run per folder (the lock), a manifest that always ends
// saying how the run ended (failure by I/O, SIGHUP, a closed stderr, a second signal), and
// clear refusals of input that would otherwise be ignored or put files at risk.
#include "apps/folder_lock.hpp"
#include "apps/interrupt.hpp"
#include "apps/run_output.hpp"
#include "core/errors.hpp"
#include "cli_helpers.hpp"

#include <sys/resource.h>

#include <csignal>
#include <fstream>
#include <iterator>

namespace {

using namespace swimcont_test;
namespace app = swimcont::app;

// A simulation far longer than any test: only a signal ends it.
const std::string kLongRun =
    "model:\n  plugin: duffing\nsimulate:\n  periods: 100000000\n  until_converged: false\n"
    "  samples_per_period: 1\noutput: long\n";
// The case-4 diagram of the paper with a small constant step (several seconds).
const std::string kCase4Slow =
    "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}\n"
    "continue:\n  parameter: omega\n  range: [0.085, 10]\n  scale: log\n"
    "  start: {symmetric: \"true\", transient_periods: 5}\n  mesh: {ntst: 50, ncol: 4, adapt_every: 3}\n"
    "  step: {initial: 0.02, max: 0.02}\noutput: run\n";
// A continuation of a few dozen points (well under a second).
const std::string kShortContinuation =
    "model:\n  plugin: duffing\n  parameters: {omega: 1.2, A: 0.4}\ncontinue:\n  parameter: omega\n"
    "  range: [1.0, 1.4]\n  max_points: 30\n  start: {transient_periods: 20}\n  mesh: {ntst: 10, ncol: 3}\n"
    "output: run\n";
const std::string kShortRun = "model:\n  plugin: duffing\nsimulate:\n  periods: 5\noutput: short\n";

class RunFolderTest : public CliTest {
 protected:
  // Starts the long run and waits until its manifest exists (the folder is created and locked).
  pid_t start_long_run(const std::string& output = "long") {
    write("long.yaml", kLongRun);
    const pid_t pid = start({"simulate", "long.yaml", "--quiet", "--output", output});
    EXPECT_TRUE(wait_for_file(dir_ / output / "manifest.json", 30)) << "the long run never started";
    return pid;
  }
  // A completed short continuation in run/ whose manifest is then made to say `status`.
  bool short_run_saying(const std::string& status) {
    write("case.yaml", kShortContinuation);
    if (run({"continue", "case.yaml", "--quiet"}).status != 0) return false;
    auto manifest = read_json(dir_ / "run" / "manifest.json");
    manifest["status"] = status;
    std::ofstream(dir_ / "run" / "manifest.json") << manifest.dump(2);
    return true;
  }
  RunResult stop(pid_t pid, int signal_number = SIGTERM) {
    EXPECT_EQ(::kill(pid, signal_number), 0);
    return finish(pid);
  }
};

TEST_F(RunFolderTest, LiveRunsFolderIsRefusedEvenWithForce) {
  const pid_t pid = start_long_run();
  const std::string before = read_file(dir_ / "long" / "manifest.json");
  write("other.yaml", "model:\n  plugin: linear_oscillator\nsimulate:\n  periods: 3\noutput: long\n");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", "other.yaml", "--force"}, {"simulate", "other.yaml"}}) {
    const RunResult second = run(args);
    EXPECT_EQ(second.status, 2) << second.err;
    if (args.size() == 3) {  // with --force it gets as far as the lock, which names its owner
      EXPECT_TRUE(contains(second.err, "in use by a run still going")) << second.err;
      EXPECT_TRUE(contains(second.err, "process " + std::to_string(pid))) << second.err;
    }
  }
  EXPECT_EQ(read_file(dir_ / "long" / "manifest.json").substr(0, 200), before.substr(0, 200));
  const RunResult first = stop(pid);
  EXPECT_EQ(first.status, 128 + SIGTERM) << first.err;
  const auto manifest = read_json(dir_ / "long" / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_EQ(manifest["model"]["plugin"], "duffing");  // nothing of the other run mixed in
  EXPECT_FALSE(fs::exists(dir_ / "long" / app::kLockFileName)) << "the lock outlived its run";
  // The folder is free again.
  const RunResult after = run({"simulate", "other.yaml", "--force", "--quiet"});
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(read_json(dir_ / "long" / "manifest.json")["model"]["plugin"], "linear_oscillator");
}

TEST_F(RunFolderTest, LockHeldByAnotherProcessRefusesResumeAndForce) {
  // A continue run's folder, interrupted at once, then locked by this test process as a second
  // `swimcont` would hold it: neither --resume nor --force may touch it.
  ASSERT_TRUE(short_run_saying("interrupted"));
  const std::string saved = read_file(dir_ / "run" / "branches.csv");
  {
    const pid_t holder = ::fork();
    if (holder == 0) {  // holds the lock for two seconds, as a live run would
      auto lock = app::FolderLock::acquire(dir_ / "run");
      ::sleep(2);
      ::_exit(0);
    }
    ASSERT_TRUE(wait_for_file(dir_ / "run" / app::kLockFileName, 5));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (const std::vector<std::string>& args : {std::vector<std::string>{"continue", "case.yaml", "--resume"},
                                                 {"continue", "case.yaml", "--force"}}) {
      const RunResult r = run(args);
      EXPECT_EQ(r.status, 2) << r.err;
      EXPECT_TRUE(contains(r.err, "in use by a run still going")) << r.err;
    }
    int raw = 0;
    ::waitpid(holder, &raw, 0);
  }
  EXPECT_EQ(read_file(dir_ / "run" / "branches.csv"), saved);
  EXPECT_EQ(read_json(dir_ / "run" / "manifest.json")["status"], "interrupted");
}

TEST_F(RunFolderTest, TwoSimultaneousResumesOneRuns) {
  // Both resumes start at once; the lock lets exactly one through. The case-4 diagram with a
  // small constant step: several seconds of work left after the first branch.
  write("case.yaml", kCase4Slow);
  const pid_t first = start({"continue", "case.yaml", "--quiet"});
  ASSERT_TRUE(wait_for_file(dir_ / "run" / "branches.csv", 60));
  const RunResult stopped = stop(first);
  ASSERT_EQ(stopped.status, 128 + SIGTERM) << stopped.err;
  // Resume twice at once, each with its own stderr.
  auto start_resume = [&](const std::string& err) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      const int fd = ::open((dir_ / err).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDERR_FILENO);
      ::execl(SWIMCONT_EXECUTABLE, SWIMCONT_EXECUTABLE, "continue", "case.yaml", "--resume", "--quiet", nullptr);
      ::_exit(127);
    }
    return pid;
  };
  const pid_t a = start_resume("a.err"), b = start_resume("b.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int statuses[2] = {0, 0};
  int index = 0;
  for (pid_t pid : {a, b}) {
    ::kill(pid, SIGTERM);  // the one that runs stops and saves; the refused one has already exited
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    statuses[index++] = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  }
  const int refused = (statuses[0] == 2) + (statuses[1] == 2);
  EXPECT_EQ(refused, 1) << statuses[0] << " " << statuses[1] << "\n" << read_file(dir_ / "a.err") << read_file(dir_ / "b.err");
  EXPECT_TRUE(contains(read_file(dir_ / "a.err") + read_file(dir_ / "b.err"), "in use by a run still going"));
  EXPECT_EQ(read_json(dir_ / "run" / "manifest.json")["resumed"].size(), 1u);
}

TEST_F(RunFolderTest, KilledRunsLockAndTemporariesAreClearedByResume) {
  write("case.yaml", kCase4Slow);
  const pid_t pid = start({"continue", "case.yaml", "--quiet"});
  // Killed as soon as the manifest lists the first branch (the second still has most of the run's
  // 0.7 s to go: a fixed wait instead lost the race once the solver got faster).
  ASSERT_TRUE(wait_for_saved_branch(dir_ / "run", 60));
  ASSERT_EQ(stop(pid, SIGKILL).status, 128 + SIGKILL);
  EXPECT_TRUE(fs::exists(dir_ / "run" / app::kLockFileName)) << "SIGKILL leaves the file (not the flock)";
  write("run/.branches.csv.tmp-999999-3", "half a table");
  write("run/profiles/.label_9.json.tmp-999999-4", "{");
  const RunResult resumed = run({"continue", "case.yaml", "--resume", "--quiet"});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(read_json(dir_ / "run" / "manifest.json")["status"], "completed");
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "run")) {
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp-")) << entry.path();
    EXPECT_NE(entry.path().filename(), app::kLockFileName);
  }
}

TEST_F(RunFolderTest, UnknownManifestStatusIsNotResumed) {
  ASSERT_TRUE(short_run_saying("banana"));
  const RunResult r = run({"continue", "case.yaml", "--resume"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "status 'banana'")) << r.err;
  EXPECT_EQ(read_json(dir_ / "run" / "manifest.json")["status"], "banana");  // left as it was
}

TEST_F(RunFolderTest, SighupIsAnInterruptLikeSigterm) {
  const pid_t pid = start_long_run();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const RunResult r = stop(pid, SIGHUP);
  EXPECT_EQ(r.status, 128 + SIGHUP) << r.err;
  const auto manifest = read_json(dir_ / "long" / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_TRUE(contains(manifest["message"].get<std::string>(), "signal " + std::to_string(SIGHUP)));
  EXPECT_TRUE(fs::exists(dir_ / "long" / "summary.json"));
}

TEST_F(RunFolderTest, ClosedStderrPipeDoesNotKillTheRun) {
  // stderr is a pipe nobody reads: without SIGPIPE ignored the first log line would kill the run.
  write("short.yaml", kShortRun);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    if (::chdir(dir_.c_str()) != 0) ::_exit(127);
    ::dup2(fds[1], STDERR_FILENO);
    ::dup2(fds[1], STDOUT_FILENO);
    ::execl(SWIMCONT_EXECUTABLE, SWIMCONT_EXECUTABLE, "simulate", "short.yaml", "--verbose", nullptr);
    ::_exit(127);
  }
  ::close(fds[0]);
  ::close(fds[1]);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_EQ(read_json(dir_ / "short" / "manifest.json")["status"], "completed");
  EXPECT_EQ(read_json(dir_ / "short" / "summary.json")["periods_run"], 5);
}

TEST_F(RunFolderTest, FullDiskMarksTheRunFailed) {
  // A file-size limit makes the trajectory's write fail as a full disk would (EFBIG instead of
  // ENOSPC); the manifest, small, must still end "failed" with the reason.
  write("big.yaml",
        "model:\n  plugin: duffing\nsimulate:\n  periods: 2000\n  until_converged: false\n"
        "  samples_per_period: 200\noutput: big\n");
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir_.c_str()) != 0) ::_exit(127);
    const int err = ::open((dir_ / ".stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(err, STDERR_FILENO);
    const rlimit limit{1 << 20, 1 << 20};  // 1 MiB per file
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::execl(SWIMCONT_EXECUTABLE, SWIMCONT_EXECUTABLE, "simulate", "big.yaml", "--quiet", nullptr);
    ::_exit(127);
  }
  const RunResult r = finish(pid);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "trajectory.csv")) << r.err;
  const auto manifest = read_json(dir_ / "big" / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_TRUE(contains(manifest["message"].get<std::string>(), "trajectory.csv")) << manifest["message"];
  EXPECT_FALSE(fs::exists(dir_ / "big" / app::kLockFileName));
}

TEST(SecondSignal, AbortsAtOnceLeavingAnInterruptedManifest) {
  // In a child: a running manifest is written, then two signals of different kinds arrive.
  const fs::path folder = fs::temp_directory_path() / ("swimcont_second_signal_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  const pid_t pid = ::fork();
  if (pid == 0) {
    app::InterruptGuard guard;
    app::OutputFolder out(folder, false);
    app::RunManifest manifest("simulate", {"swimcont", "simulate", "x.yaml"});
    manifest.write(out);
    std::raise(SIGINT);  // the first: a request, polled by the run
    if (!app::interrupt_requested()) ::_exit(10);
    std::raise(SIGTERM);  // the second, of another kind: the process ends here
    ::_exit(11);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 128 + SIGTERM);
  const auto manifest = read_json(folder / "manifest.json");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_TRUE(contains(manifest["message"].get<std::string>(), "second signal"));
  EXPECT_FALSE(manifest["end_time"].is_null());
  for (const auto& entry : fs::directory_iterator(folder))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp-")) << entry.path();
  fs::remove_all(folder);
}

// A group of files (a checkpoint's tables, a branch's profiles) is written file by file, each
// complete before it is renamed, their folders synced once at the end: every file in place and
// recorded in order; a file that cannot be written stops the group with an error, the files
// before it in place, no temporary left behind.
TEST(OutputFolderGroup, WritesEachFileAtomicallyAndStopsAtTheFirstFailure) {
  const fs::path folder = fs::temp_directory_path() / ("swimcont_group_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  {
    app::OutputFolder out(folder, false);
    fs::create_directories(folder / "profiles");
    out.write_group({{"a.csv", "x\n1\n"}, {"profiles/label_1.csv", "s\n0\n"}, {"b.json", "{}\n"}});
    EXPECT_EQ(out.files(), (std::vector<std::string>{"a.csv", "profiles/label_1.csv", "b.json"}));
    std::ifstream in(folder / "profiles" / "label_1.csv");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, "s\n0\n");
    EXPECT_THROW(out.write_group({{"c.csv", "c\n"}, {"missing/d.csv", "d\n"}, {"e.csv", "e\n"}}), swimcont::Error);
    EXPECT_TRUE(fs::exists(folder / "c.csv"));
    EXPECT_FALSE(fs::exists(folder / "e.csv"));
    EXPECT_EQ(out.files().back(), "c.csv");
  }
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp-")) << entry.path();
  fs::remove_all(folder);
}

// --- Input that used to be ignored or to put files at risk --------------------------------------

TEST_F(CliTest, RootOutputFolderIsRefused) {
  write("short.yaml", kShortRun);
  const RunResult r = run({"simulate", "short.yaml", "--output", "/", "--force"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "root of a file system")) << r.err;
  EXPECT_FALSE(fs::exists("/manifest.json"));
}

TEST_F(CliTest, ForceNeverPutsTheConfigurationAtRisk) {
  fs::create_directories(dir_ / "out");
  write("out/manifest.json", kShortRun);  // a config that happens to carry an output file's name
  const RunResult r = run({"simulate", "out/manifest.json", "--output", "out", "--force"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "holds the configuration file")) << r.err;
  EXPECT_EQ(read_file(dir_ / "out" / "manifest.json"), kShortRun);
}

TEST_F(CliTest, EmptyPathsOnTheCommandLineAreRefused) {
  write("short.yaml", kShortRun);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", "short.yaml", "--plugin-file", ""},
        {"simulate", "short.yaml", "--output", ""}}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "must not be empty")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "short"));
}

TEST_F(CliTest, SecondYamlDocumentIsRefused) {
  write("two.yaml", kShortRun + "---\nmodel:\n  plugin: nlink\n");
  const RunResult r = run({"simulate", "two.yaml"});
  expect_one_config_error(r, 2, "two.yaml:6:1", "more than one YAML document", dir_ / "short");
  // A single document with its explicit markers is one document.
  write("one.yaml", "%YAML 1.2\n---\n" + kShortRun + "...\n# the end\n");
  EXPECT_EQ(run({"simulate", "one.yaml", "--quiet"}).status, 0);
}

TEST_F(CliTest, ExplicitStringTagIsNotANumber) {
  write("tag.yaml", "model:\n  plugin: duffing\nsimulate:\n  periods: !!str 10\noutput: short\n");
  const RunResult r = run({"simulate", "tag.yaml"});
  expect_one_config_error(r, 2, "tag.yaml:4:12", "expected an integer", dir_ / "short");
}

TEST_F(CliTest, ControlCharactersAreNotEchoedToTheTerminal) {
  write("escape.yaml", "model:\n  plugin: \"nl\\e[31mink\"\nsimulate:\n  \"peri\\e]0;x\\aods\": 3\noutput: short\n");
  const RunResult r = run({"simulate", "escape.yaml"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\a'), std::string::npos) << r.err;
  EXPECT_TRUE(contains(r.err, "\\x1B")) << r.err;
}

TEST_F(CliTest, OversizeConfigurationIsRefusedBeforeParsing) {
  // 25 MB of initial state: refused by its size, at once, not after gigabytes of parsing.
  std::string text = "model:\n  plugin: duffing\nsimulate:\n  initial_state: [";
  text.reserve(26u << 20);
  while (text.size() < (25u << 20)) text += "0.125, ";
  text += "0]\noutput: short\n";
  write("huge.yaml", text);
  const auto begin = std::chrono::steady_clock::now();
  const RunResult r = run({"simulate", "huge.yaml"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "a configuration file may have")) << r.err;
  EXPECT_LT(seconds, 10.0);  // a generous bound: parsing it took minutes and 2.4 GB
  EXPECT_FALSE(fs::exists(dir_ / "short"));
}

TEST_F(CliTest, AliasBombIsRefusedBeforeItExpands) {
  // Seven levels of ten aliases: 10^7 values from eight lines, in a key the table accepts.
  std::string text = "model:\n  plugin: duffing\nsimulate:\n  initial_state: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int level = 1; level <= 7; ++level) {  // appended piecewise: GCC 12's -Wrestrict misfires on +
    text.append("x").append(std::to_string(level)).append(": &l").append(std::to_string(level)).append(" [");
    for (int i = 0; i < 10; ++i) text.append(i ? ", *l" : "*l").append(std::to_string(level - 1));
    text.append("]\n");
  }
  write("bomb.yaml", text + "output: short\n");
  const RunResult r = run({"simulate", "bomb.yaml"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "YAML aliases")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "short"));
}

}  // namespace

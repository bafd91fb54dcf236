// Running the real `swimcont` binary (SWIMCONT_EXECUTABLE) from a test: a scratch folder per
// test, swimcont started in it with stdout and stderr to files (so a test can signal it while
// it runs), its exit status (128 + signal when a signal ended it) and its output.
#pragma once

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace swimcont_test {

namespace fs = std::filesystem;

struct RunResult {
  int status = -1;  // exit status, or 128 + signal
  std::string out, err;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }

inline size_t count_lines(const std::string& text) {
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The folder of the plugins that are broken on purpose (models/broken_plugins).
inline fs::path test_plugin_dir() { return fs::path(SWIMCONT_BINARY_DIR) / "test_plugins"; }

// Waits up to `seconds` for a file to appear; true if it did.
inline bool wait_for_file(const fs::path& p, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(p)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Waits up to `seconds` until a continue run's manifest in `out` lists a saved branch (written
// after the branch's tables: a resume trusts the manifest alone); true if it did.
inline bool wait_for_saved_branch(const fs::path& out, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    try {
      const nlohmann::json m = read_json(out / "manifest.json");
      if (m.contains("branches") && m["branches"].is_array() && !m["branches"].empty()) return true;
    } catch (const std::exception&) {  // not there yet, or being replaced
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// A scratch folder per test, removed afterwards.
// A mistake in one command section of a config file, and where its one message must point
// (the parameterised bad-input tests of continue and optimise).
struct BadSection {
  std::string name;
  std::string section;   // the command's section, appended to a valid model section
  std::string location;  // "case.yaml:LINE:COLUMN: key 'a.b'"
  std::string problem;
};
inline void PrintTo(const BadSection& b, std::ostream* os) { *os << b.name; }

// What every configuration mistake gives: the exit status, one message "error: LOCATION: ..."
// naming the problem with nothing logged before it, and no output folder.
inline void expect_one_config_error(const RunResult& r, int status, const std::string& location,
                                    const std::string& problem, const fs::path& output) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_TRUE(contains(r.err, "error: " + location + ": ")) << r.err;
  EXPECT_TRUE(contains(r.err, problem)) << r.err;
  EXPECT_EQ(r.err.find("error:"), r.err.rfind("error:")) << r.err;  // one message
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;                  // and nothing before it
  EXPECT_FALSE(fs::exists(output)) << "an output folder was created";
}

class CliTest : public ::testing::Test {
 protected:
  using Environment = std::vector<std::pair<std::string, std::string>>;

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("swimcont_cli_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  // Starts swimcont (executable_) in the scratch folder with stdout and stderr to files; returns its pid.
  pid_t start(const std::vector<std::string>& args, const Environment& environment = {}) const {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::chdir(dir_.c_str()) != 0) ::_exit(127);
      const int out = ::open((dir_ / ".stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open((dir_ / ".stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, STDOUT_FILENO);
      ::dup2(err, STDERR_FILENO);
      for (const auto& [name, value] : environment) ::setenv(name.c_str(), value.c_str(), 1);
      std::vector<std::string> argv_storage{executable_.string()};
      argv_storage.insert(argv_storage.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (auto& a : argv_storage) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    return pid;
  }

  RunResult finish(pid_t pid) const {
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    r.out = read_file(dir_ / ".stdout");
    r.err = read_file(dir_ / ".stderr");
    return r;
  }

  RunResult run(const std::vector<std::string>& args, const Environment& environment = {}) const {
    return finish(start(args, environment));
  }

  fs::path dir_;
  fs::path executable_ = SWIMCONT_EXECUTABLE;  // what start() runs
};

}  // namespace swimcont_test

// The launcher swimcont_mpi (apps/mpi/launcher.cpp) where its MPI module cannot be used
// (docs/user-guide.md, "MPI"): the module missing, a library the module needs missing (as Open
// MPI's runtime would be), a file that is not the module. Each gives one message naming what is
// missing and the way out, exit status 3, and no output folder. The failures are real ones: the
// launcher is copied to a folder of the test's own, alone or beside a stand-in module
// (tests/mpi_launcher/module.cpp) whose library is left out; the same copy with that library
// runs the stand-in, and the build tree's launcher runs the real module.
#include "cli_helpers.hpp"

namespace swimcont_test {
namespace {

#ifdef SWIMCONT_MPI_EXECUTABLE

const std::string kModuleFile = fs::path(SWIMCONT_MPI_MODULE).filename().string();

class MpiLauncher : public CliTest {
 protected:
  // The launcher copied into bin/ of the scratch folder, with `files` (source, name) beside it.
  void install_launcher(const std::vector<std::pair<fs::path, std::string>>& files) {
    fs::create_directories(dir_ / "bin");
    executable_ = dir_ / "bin" / "swimcont_mpi";
    fs::copy_file(SWIMCONT_MPI_EXECUTABLE, executable_);
    for (const auto& [source, name] : files) fs::copy_file(source, dir_ / "bin" / name);
  }
  // A sweep command line: a launcher that ran it would create the output folder `out`.
  RunResult run_sweep() {
    write("case.yaml", "model:\n  plugin: duffing\nsweep:\n  job: orbit\n  values: {A: [0.5]}\noutput: out\n");
    return run({"sweep", "case.yaml", "-q"});
  }
  // One message, "error: ..." first, the threaded way out, status 3, nothing written.
  void expect_refused(const RunResult& r, const std::string& what) {
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_EQ(r.err.rfind("error: swimcont_mpi", 0), 0u) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_TRUE(contains(r.err, what)) << r.err;
    EXPECT_TRUE(contains(r.err, "nothing was run")) << r.err;
    EXPECT_TRUE(contains(r.err, "`swimcont sweep CONFIG --jobs N`")) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "an output folder was created";
  }
};

TEST_F(MpiLauncher, WithoutItsModuleSaysWhereItLooked) {
  install_launcher({});
  const RunResult r = run_sweep();
  expect_refused(r, "its MPI module " + kModuleFile + " is missing");
  EXPECT_TRUE(contains(r.err, (dir_ / "bin" / kModuleFile).string())) << r.err;
  EXPECT_TRUE(contains(r.err, ", " + dir_.string() + "/lib")) << r.err;  // the install's <libdir>/swimcont
  EXPECT_TRUE(contains(r.err, "/swimcont/" + kModuleFile + ")")) << r.err;
  EXPECT_TRUE(contains(r.err, "cmake --install")) << r.err;
}

// As with the Open MPI runtime missing: the loader's own words name the missing library.
TEST_F(MpiLauncher, AMissingLibraryOfTheModuleIsNamed) {
  install_launcher({{SWIMCONT_TEST_MPI_MODULE, kModuleFile}});
  const std::string library = fs::path(SWIMCONT_TEST_MPI_DEPENDENCY).filename().string();
  const RunResult r = run_sweep();
  expect_refused(r, "cannot load its MPI module " + (dir_ / "bin" / kModuleFile).string() + ": " + library +
                        ": cannot open shared object file");
  EXPECT_TRUE(contains(r.err, "apt-get install openmpi-bin")) << r.err;
  EXPECT_TRUE(contains(r.err, "libopenmpi3")) << r.err;
}

// The same copy with the library beside the module: the launcher runs the module with the
// command line and exits with its status (the stand-in's library returns 42).
TEST_F(MpiLauncher, WithTheLibraryTheModuleRunsWithTheCommandLine) {
  install_launcher({{SWIMCONT_TEST_MPI_MODULE, kModuleFile},
                    {SWIMCONT_TEST_MPI_DEPENDENCY, fs::path(SWIMCONT_TEST_MPI_DEPENDENCY).filename().string()}});
  const RunResult r = run({"sweep", "case.yaml", "-q"});
  EXPECT_EQ(r.status, 42) << r.err;
  EXPECT_EQ(r.out, "test module: sweep case.yaml -q\n");
  EXPECT_EQ(r.err, "");
}

TEST_F(MpiLauncher, AFileThatIsNotTheModuleIsRefused) {
  install_launcher({{SWIMCONT_TEST_MPI_DEPENDENCY, kModuleFile}});
  expect_refused(run_sweep(), "is not swimcont's MPI module (it has no swimcont_mpi_main)");
}

// The build tree's launcher finds the real module beside itself; with one process it is swimcont.
TEST_F(MpiLauncher, TheBuildTreeLauncherRunsTheRealModule) {
  executable_ = SWIMCONT_MPI_EXECUTABLE;
  const RunResult r = run({"--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("swimcont ", 0), 0u) << r.out;
}

#else

TEST(MpiLauncher, NeedsTheMpiBuild) { GTEST_SKIP() << "built without MPI (swimcont_mpi)"; }

#endif

}  // namespace
}  // namespace swimcont_test

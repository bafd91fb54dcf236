// `swimcont plot` end to end: the real swimcont binary (SWIMCONT_EXECUTABLE)
// makes a small simulate and a small continue folder, then plots them headless (no DISPLAY; the
// package swimcont.plot uses matplotlib's Agg backend). Each figure must be a valid PNG (signature, IHDR
// chunk, a size no blank figure has) or SVG, listed on stdout; the errors (no folder, not a
// swimcont folder, unknown --y column, matplotlib missing) must give their exit status and a
// message that says what to do.
#include "cli_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using swimcont_test::contains;
using swimcont_test::read_file;
using swimcont_test::RunResult;
namespace fs = std::filesystem;

[[maybe_unused]] uint32_t big_endian_u32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// Empty matplotlib axes with their tick labels save to 13 kB (PNG, 150 dpi, 7 x 6 in) and 11 kB
// (SVG); the figures here, with curves, markers, labels and legends, measured 80-550 kB.
constexpr size_t kMinimumFigureBytes = 20000;

// PNG signature, then the IHDR chunk first with the image size (PNG spec, section 5.2-5.3).
[[maybe_unused]] void expect_valid_png(const fs::path& file, uint32_t min_width = 400, uint32_t min_height = 300) {
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const std::string bytes = read_file(file);
  ASSERT_GE(bytes.size(), 33u) << file;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << file << ": no PNG signature";
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << file;
  EXPECT_GE(big_endian_u32(bytes, 16), min_width) << file << ": width";
  EXPECT_GE(big_endian_u32(bytes, 20), min_height) << file << ": height";
  EXPECT_GE(bytes.size(), kMinimumFigureBytes) << file << ": too small to hold a figure";
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND") << file << ": truncated";
}

[[maybe_unused]] void expect_valid_svg(const fs::path& file) {
  ASSERT_TRUE(fs::is_regular_file(file)) << file;
  const std::string text = read_file(file);
  EXPECT_TRUE(text.starts_with("<?xml")) << file;
  EXPECT_TRUE(contains(text, "<svg")) << file;
  EXPECT_TRUE(contains(text, "</svg>")) << file << ": truncated";
  EXPECT_GE(text.size(), kMinimumFigureBytes) << file;
}

// swimcont_test::CliTest: a scratch folder per test, swimcont run in it (tests/cli_helpers.hpp).
class PlotTest : public swimcont_test::CliTest {
 protected:
  // Headless: no display, whatever the environment of the test run has.
  RunResult run(const std::vector<std::string>& args, Environment environment = {}) const {
    environment.emplace_back("DISPLAY", "");
    environment.emplace_back("MPLBACKEND", "Agg");
    return CliTest::run(args, environment);
  }

  // Case 1 of the paper for three periods (the transient and the converging orbit).
  fs::path simulate_folder() const {
    write("simulate.yaml",
          "model:\n  plugin: nlink\n  options: {links: 3}\n"
          "  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 1, k_2: 1, gamma_2: 1.5707963267948966}\n"
          "simulate:\n  initial_state: [2, 0]\n  periods: 3\n  until_converged: false\n"
          "  samples_per_period: 60\n"
          "output: sim\n");
    const RunResult r = run({"simulate", "simulate.yaml", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return dir_ / "sim";
  }

  // Case 4 in omega on [1, 10], coarse mesh: both pitchforks, the two asymmetric branches
  // switched onto there, a user point on each (about 3 s).
  fs::path continue_folder() const {
    write("continue.yaml",
          "model:\n  plugin: nlink\n  options: {links: 3}\n"
          "  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}\n"
          "continue:\n  parameter: omega\n  range: [1, 10]\n  scale: log\n  user_points: [2]\n"
          "  start:\n    symmetric: \"true\"\n    transient_periods: 5\n"
          "  mesh: {ntst: 20, ncol: 4}\n  step: {max: 0.5}\n"
          "output: cont\n");
    const RunResult r = run({"continue", "continue.yaml", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return dir_ / "cont";
  }
};

#ifdef SWIMCONT_PLOT_PACKAGE_BUILT
// The figures are drawn by the Python package (swimcont.plot), built with the Python module:
// these tests run where it is (not under SWIMCONT_SANITIZE; see the #else below).
TEST_F(PlotTest, SimulateFolderGivesTimeSeriesPhasePortraitTrajectoryAndAnimation) {
  const fs::path folder = simulate_folder();
  ASSERT_TRUE(fs::is_regular_file(folder / "trajectory.csv"));
  const RunResult r = run({"plot", folder.string(), "--format", "png,svg"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path figures = folder / "figures";  // the default place
  for (const char* name : {"timeseries", "phase_portrait", "trajectory"}) {
    expect_valid_png(figures / (std::string(name) + ".png"));
    expect_valid_svg(figures / (std::string(name) + ".svg"));
    EXPECT_TRUE(contains(r.out, (figures / (std::string(name) + ".png")).string())) << "not listed: " << name;
  }
  // Debian's python3-matplotlib depends on python3-pil, so the animation is always made here.
  const std::string gif = read_file(figures / "stroke.gif");
  EXPECT_TRUE(gif.starts_with("GIF89a") || gif.starts_with("GIF87a")) << "stroke.gif is not a GIF";
  EXPECT_GE(gif.size(), kMinimumFigureBytes);
  // Nothing but the figures: no temporary files left behind.
  for (const auto& entry : fs::directory_iterator(figures))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
}

TEST_F(PlotTest, ContinueFolderGivesBifurcationDiagramsAndOrbitProfiles) {
  const fs::path folder = continue_folder();
  ASSERT_TRUE(fs::is_regular_file(folder / "branches.csv"));
  const fs::path out = dir_ / "figs";
  RunResult r = run({"plot", folder.string(), "--output", out.string(), "--format", "png"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The paper's Fig. 6 (mean phi_1 and max |lambda| against omega), every labelled orbit, and
  // the orbits at the start and user points overlaid (Fig. 4b).
  for (const char* name : {"bifurcation-mean_phi_1-max_multiplier.png", "profiles.png", "orbits.png"}) {
    expect_valid_png(out / name);
    EXPECT_TRUE(contains(r.out, (out / name).string())) << "not listed: " << name;
  }
  EXPECT_FALSE(fs::exists(out / "bifurcation-mean_phi_1-max_multiplier.svg")) << "--format png wrote an SVG";

  // Chosen observables, linear axis, PDF, --quiet prints nothing.
  r = run({"plot", folder.string(), "--output", out.string(), "--y", "d,V_bar", "--linx", "--format", "pdf", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string pdf = read_file(out / "bifurcation-d-V_bar.pdf");
  EXPECT_TRUE(pdf.starts_with("%PDF-")) << "not a PDF";
  EXPECT_GE(pdf.size(), 12000u) << "empty two-panel axes are 6 kB as PDF; this figure measured 28 kB";
}

TEST_F(PlotTest, OptimiseFolderGivesTheOptimisationHistoryAndTheOptimalOrbit) {
  // Case 2, the fastest (omega, k_2): two variables, so the history has the path panel too.
  write("optimise.yaml",
        "model:\n  plugin: nlink\n  options: {links: 3}\n  parameters: {omega: 3, A_1: 0.5, A_2: 0, k_1: 1, k_2: 1}\n"
        "optimise:\n  objective: V_bar\n  absolute: true\n  variables: {omega: [0.5, 20], k_2: [0.1, 10]}\n"
        "  mesh: {ntst: 30}\noutput: opt\n");
  RunResult r = run({"optimise", "optimise.yaml", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = run({"plot", (dir_ / "opt").string(), "--format", "png,svg"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path figures = dir_ / "opt" / "figures";
  for (const char* name : {"optimisation", "optimum"}) {
    expect_valid_png(figures / (std::string(name) + ".png"));
    expect_valid_svg(figures / (std::string(name) + ".svg"));
    EXPECT_TRUE(contains(r.out, (figures / (std::string(name) + ".png")).string())) << "not listed: " << name;
  }
}

#endif  // SWIMCONT_PLOT_PACKAGE_BUILT

TEST_F(PlotTest, ErrorsSayWhatIsWrongAndWhatToDo) {
  // No such folder, and a folder that no swimcont run wrote: usage errors, before Python runs.
  RunResult r = run({"plot", (dir_ / "absent").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "no folder")) << r.err;
  fs::create_directories(dir_ / "not_a_run");
  write("not_a_run/notes.txt", "hello\n");
  r = run({"plot", (dir_ / "not_a_run").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "not a swimcont output folder")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "not_a_run" / "figures"));
  // A manifest from a command plot does not draw, and a run that saved no results.
  fs::create_directories(dir_ / "other");
  write("other/manifest.json", R"({"command": "frobnicate", "status": "completed"})");
  r = run({"plot", (dir_ / "other").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "swimcont frobnicate")) << r.err;
  write("other/manifest.json", R"({"command": "optimise", "status": "failed"})");
  r = run({"plot", (dir_ / "other").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "no iterations.csv")) << r.err;
  write("other/manifest.json", R"({"command": "continue", "status": "failed"})");
  r = run({"plot", (dir_ / "other").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "no branches.csv")) << r.err;
  // No folder argument, and a format matplotlib is not asked for.
  EXPECT_EQ(run({"plot"}).status, 2);
  EXPECT_EQ(run({"plot", (dir_ / "other").string(), "--format", "jpg"}).status, 2);
}

#ifdef SWIMCONT_PLOT_PACKAGE_BUILT
TEST_F(PlotTest, PythonErrorsSayWhatToDo) {
  RunResult r;
  const fs::path folder = simulate_folder();
  // matplotlib missing: a package named matplotlib that fails to import, first on PYTHONPATH.
  fs::create_directories(dir_ / "no_matplotlib" / "matplotlib");
  write("no_matplotlib/matplotlib/__init__.py", "raise ImportError('matplotlib removed for this test')\n");
  r = run({"plot", folder.string()}, {{"PYTHONPATH", (dir_ / "no_matplotlib").string()}});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.err, "apt-get install python3-matplotlib")) << r.err;
  EXPECT_FALSE(fs::exists(folder / "figures")) << "a failed plot created the figures folder";
  // No Python at all.
  r = run({"plot", folder.string()}, {{"SWIMCONT_PYTHON", (dir_ / "no_such_python").string()}});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.err, "cannot run Python")) << r.err;
  EXPECT_TRUE(contains(r.err, "python3-matplotlib")) << r.err;

  // A column the run does not have: the message lists the ones it has.
  const fs::path branches = continue_folder();
  r = run({"plot", branches.string(), "--y", "mean_phi_1,no_such_column"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "no_such_column")) << r.err;
  EXPECT_TRUE(contains(r.err, "max_multiplier")) << r.err;
}
#else
// Without the Python package (SWIMCONT_BUILD_PYTHON off, as under SWIMCONT_SANITIZE) plot says
// which option builds it, after the folder checks above, and writes nothing.
TEST_F(PlotTest, WithoutThePythonPackagePlotSaysHowToBuildIt) {
  const fs::path folder = simulate_folder();
  const RunResult r = run({"plot", folder.string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "SWIMCONT_BUILD_PYTHON")) << r.err;
  EXPECT_FALSE(fs::exists(folder / "figures"));
}
#endif  // SWIMCONT_PLOT_PACKAGE_BUILT

#ifdef SWIMCONT_PLOT_PACKAGE_BUILT
// `swimcont reproduce --only`: the chosen figures of the paper, each made from its shipped
// example (Fig. 2: case 1 simulated; Fig. 6: the case-4 diagram with its pitchforks), listed
// in index.md with every image it names present and a valid PNG; the others not made.
TEST_F(PlotTest, ReproduceMakesTheChosenFiguresWithTheirIndex) {
  const fs::path out = dir_ / "reproduction";
  const RunResult r = run({"reproduce", "--output", out.string(), "--only", "fig2,fig6", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string index = read_file(out / "index.md");
  EXPECT_TRUE(contains(index, "## fig2\n")) << index;
  EXPECT_TRUE(contains(index, "## fig6\n")) << index;
  EXPECT_FALSE(contains(index, "## fig7\n")) << "a figure not asked for was made";
  EXPECT_TRUE(contains(index, "examples/case1_simulate.yaml")) << index;
  EXPECT_TRUE(contains(index, "examples/case4_continue.yaml")) << index;
  int images = 0, fig2 = 0, fig6 = 0;
  for (size_t at = index.find("](figures/"); at != std::string::npos; at = index.find("](figures/", at + 1)) {
    const size_t end = index.find(')', at);
    const std::string name = index.substr(at + 10, end - at - 10);
    expect_valid_png(out / "figures" / name);
    ++images;
    fig2 += name.starts_with("fig2_");
    fig6 += name.starts_with("fig6_");
  }
  EXPECT_GE(fig2, 3) << "time series, phase portrait, trajectory";
  EXPECT_GE(fig6, 1) << "the bifurcation diagram";
  EXPECT_EQ(images, fig2 + fig6);
  // The run behind Fig. 6 found both pitchforks.
  const auto summary = swimcont_test::read_json(out / "case4_continue" / "summary.json");
  EXPECT_EQ(summary["counts"]["pitchfork"], 2) << summary.dump(1);
}

#endif  // SWIMCONT_PLOT_PACKAGE_BUILT

TEST_F(PlotTest, ReproduceRefusesAnUnknownFigure) {
  const RunResult r = run({"reproduce", "--output", (dir_ / "r").string(), "--only", "fig2,fig99"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "no figure 'fig99'; the figures are fig2, fig3A, fig3")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r")) << "an output folder was made for a refused run";
}

#ifdef SWIMCONT_PLOT_PACKAGE_BUILT
// Hostile or cut-short data files (written by hand here, as a crash, a disk full or an editor
// could leave them): each gives one message "error: FILE:LINE: problem" naming the file and the
// line, exit status 1 (unreadable data), and no Python traceback. branches.csv is read by the
// library's output module (output/branch_table.hpp, through swimcont.read), the other files by
// the package's strict readers (python/swimcont/_files.py).
struct HostileFile {
  std::string name;
  std::string command;  // the manifest's command: simulate or continue
  std::string file;     // the file replaced
  std::string text;     // its hostile contents
  std::string where;    // "FILE:LINE" the message must name (FILE relative to the folder)
  std::string problem;
};
void PrintTo(const HostileFile& h, std::ostream* os) { *os << h.name; }

// As `continue` writes them (label 0 where a point has none: the output module reads what it writes).
const char* const kBranchesHeader =
    "branch,point,label,type,omega,norm,mean_x,mean_v,max_multiplier,stable,newton_iterations,step,formulation\n";
const char* const kBranchesRows =
    "1,0,1,start,1,0.5,0,0,0.5,1,0,0.1,symmetric\n"
    "1,1,0,,1.1,0.6,0,0,0.6,1,2,0.1,symmetric\n"
    "1,2,2,fold,1.2,0.7,0,0,1.0,0,2,0.1,symmetric\n"
    "1,3,3,end,1.3,0.8,0,0,1.2,0,3,0.1,symmetric\n";
// A branch's start is no special point (it is labelled in branches.csv only).
const char* const kSpecialPoints = "[\n  {\"label\": 2, \"type\": \"fold\", \"branch\": 1}\n]\n";
const char* const kTrajectory = "t,x,v\n0,1,0\n0.5,0.8,-0.4\n1,0.4,-0.7\n1.5,0,-0.8\n2,-0.4,-0.7\n";

class PlotHostileFile : public PlotTest, public ::testing::WithParamInterface<HostileFile> {
 protected:
  // A folder as `simulate` or `continue` of the duffing model writes it (the files plot reads).
  fs::path folder(const std::string& command) const {
    const fs::path f = dir_ / command;
    fs::create_directories(f);
    if (command == "simulate") {
      write(command + "/manifest.json", R"({"command": "simulate", "status": "completed",
        "model": {"plugin": "duffing", "state_names": ["x", "v"], "parameters": {"omega": 3.14159}}})");
      write(command + "/trajectory.csv", kTrajectory);
      write(command + "/summary.json", R"({"converged": false, "period": 2.0})");
    } else {
      write(command + "/manifest.json", R"({"command": "continue", "status": "completed",
        "resolved_config": {"continue": {"parameter": "omega"}},
        "model": {"plugin": "duffing", "state_names": ["x", "v"]}, "branches": [{"id": 1}]})");
      write(command + "/branches.csv", std::string(kBranchesHeader) + kBranchesRows);
      write(command + "/special_points.json", kSpecialPoints);
    }
    return f;
  }
};

TEST_P(PlotHostileFile, NamesTheFileAndLineOnly) {
  const HostileFile& h = GetParam();
  const fs::path f = folder(h.command);
  // The intact folder plots, so the error below is the hostile file's own.
  const RunResult intact = run({"plot", f.string(), "--format", "png", "--no-animation", "--quiet"});
  ASSERT_EQ(intact.status, 0) << "the intact folder must plot:\n" << intact.err;
  write(h.command + "/" + h.file, h.text);
  const RunResult r = run({"plot", f.string(), "--format", "png", "--no-animation"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "error: " + (f / h.where).string() + ": " + h.problem)) << r.err;
  EXPECT_FALSE(contains(r.err, "Traceback (most recent call last)")) << r.err;
  EXPECT_EQ(r.err.find("error:"), r.err.rfind("error:")) << "one message\n" << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    PlotTest, PlotHostileFile,
    ::testing::Values(
        HostileFile{"BranchesWithoutBranchColumn", "continue", "branches.csv",
                    "point,label,type,omega,norm\n0,1,start,1,0.5\n", "branches.csv:1",
                    "is not the header of a swimcont branch table (point,label,type,omega,norm)"},
        HostileFile{"BranchesCutShort", "continue", "branches.csv",
                    std::string(kBranchesHeader) + "1,0,1,start,1,0.5,0,0,0.5,1,0,0.1,symmetric\n1,1,,,1.1,0.6,0",
                    "branches.csv:3", "has 7 cells, the header 13 (a truncated or edited file?)"},
        HostileFile{"BranchesWithTextInANumberColumn", "continue", "branches.csv",
                    std::string(kBranchesHeader) + "1,0,1,start,1,0.5,0,0,0.5,1,0,0.1,symmetric\n"
                                                   "1,1,0,,one,0.6,0,0,0.6,1,2,0.1,symmetric\n",
                    "branches.csv:3", "column omega: 'one' is not a number"},
        HostileFile{"SpecialPointsCutShort", "continue", "special_points.json",
                    "[\n  {\"label\": 1, \"type\": \"start\", \"branch\": 1},\n  {\"label\": 2, \"ty",
                    "special_points.json:3", "not valid JSON: "},
        HostileFile{"SpecialPointWithoutType", "continue", "special_points.json",
                    "[\n  {\"label\": 1, \"type\": \"start\"},\n  {\"label\": 2,\n   \"branch\": 1}\n]\n",
                    "special_points.json:3", "point 1 has no \"type\""},
        HostileFile{"SpecialPointsNotAnArray", "continue", "special_points.json", "{\"label\": 1}\n",
                    "special_points.json:1", "expected a JSON array, got dict"},
        HostileFile{"TrajectoryWithoutTime", "simulate", "trajectory.csv", "x,v\n1,0\n0.8,-0.4\n",
                    "trajectory.csv:1", "no column 't' in the header (it has: x, v)"},
        HostileFile{"TrajectoryWithTextInACell", "simulate", "trajectory.csv", "t,x,v\n0,1,0\n0.5,0.8,-0.4\n1,x,-0.7\n",
                    "trajectory.csv:4", "column 'x': 'x' is not a number"},
        HostileFile{"SummaryNotAnObject", "simulate", "summary.json", "[1, 2]\n", "summary.json:1",
                    "expected a JSON object, got list"}),
    [](const auto& info) { return info.param.name; });
#endif  // SWIMCONT_PLOT_PACKAGE_BUILT

}  // namespace

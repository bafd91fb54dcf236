// `swimcont plot` draws the swimmer from the body geometry the model declares and the manifest
// records (model.body; docs/plugin-guide.md, docs/plotting.md), not from knowing a plugin: the
// magnetic swimmer gets its trajectory with sketches, and the same folder with a manifest that
// predates the geometry gets no trajectory (and no error).
#include "cli_helpers.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using swimcont_test::contains;
using swimcont_test::read_file;
using swimcont_test::RunResult;
namespace fs = std::filesystem;

class PlotBodyGeometryTest : public swimcont_test::CliTest {
 protected:
  RunResult run_headless(const std::vector<std::string>& args) const {
    return run(args, {{"DISPLAY", ""}, {"MPLBACKEND", "Agg"}});
  }
};

#ifdef SWIMCONT_PLOT_PACKAGE_BUILT  // the figures need the Python package (tests/CMakeLists.txt)
TEST_F(PlotBodyGeometryTest, TheMagneticSwimmerIsDrawnFromItsDeclaredBodyAndAnOldManifestGetsNoSketches) {
  write("magnetic.yaml",
        "model:\n  plugin: magnetic\n  options: {links: 3}\n"
        "simulate:\n  initial_state: [0, 0, 0]\n  periods: 2\n  until_converged: false\n  samples_per_period: 40\n"
        "output: sim\n");
  ASSERT_EQ(run({"simulate", "magnetic.yaml", "--quiet"}).status, 0);
  const nlohmann::json manifest = nlohmann::json::parse(read_file(dir_ / "sim" / "manifest.json"));
  const nlohmann::json& body = manifest["model"]["body"];
  ASSERT_EQ(body["links"].size(), 3u);
  EXPECT_EQ(body["reference_link"], 0);
  EXPECT_EQ(body["links"][2]["angle"], (nlohmann::json{{"phi_1", 1.0}, {"phi_2", 1.0}}));
  EXPECT_EQ(manifest["model"]["orientation_state"], "theta_1");
  EXPECT_EQ(manifest["model"]["angle_states"], (nlohmann::json{{"theta_1", 2.0 * 3.141592653589793}}));

  const RunResult r = run_headless({"plot", "sim", "--format", "png", "--no-animation", "--output", "figures"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "figures" / "trajectory.png")) << r.out;
  EXPECT_TRUE(contains(r.out, "trajectory.png")) << r.out;

  // The manifest without the geometry (as written before the model described its body).
  nlohmann::json old = manifest;
  old["model"].erase("body");
  std::ofstream(dir_ / "sim" / "manifest.json") << old.dump();
  const RunResult without = run_headless({"plot", "sim", "--format", "png", "--no-animation", "--output", "old"});
  ASSERT_EQ(without.status, 0) << without.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "old" / "timeseries.png")) << without.out;
  EXPECT_FALSE(fs::exists(dir_ / "old" / "trajectory.png")) << without.out;
}

#endif

}  // namespace

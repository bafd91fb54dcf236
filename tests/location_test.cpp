// The location of special points (continuation/test_functions.cpp, EventLocator::zero_of) on a
// real job: its work, counted by corrector_counts() per use, and where it puts the points.
#include "apps/command.hpp"
#include "continuation/continuation.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace swimcont {
namespace {

namespace fs = std::filesystem;

struct UseCount {
  long iterations = 0, locations = 0, trials = 0;
};

UseCount count(CorrectionUse use) {
  CorrectorCounts::Use& u = corrector_counts().of(use);
  return {u.iterations.load(), u.locations.load(), u.trials.load()};
}

UseCount since(const UseCount& before, CorrectionUse use) {
  const UseCount now = count(use);
  return {now.iterations - before.iterations, now.locations - before.locations, now.trials - before.trials};
}

// magnetic_b: each asymmetric branch turns sharply at its fold (b = 2.112), where the fold and
// the extrema of d and V_bar are located at one corner. There the hyperplane of a trial cuts the
// branch a second time, on the far side of the corner, and the corrector converges there (the
// fold test -0.93 against ends of 0.04): kept as an end of the bracket, such a trial stalled the
// location (60 trials and 590 iterations per fold, 42-54 trials per extremum; 3302 iterations
// for the 2 folds and 16 extrema in all, of the job's 3716). Off-arc trials now count as failed,
// for every test function (docs/benchmarks.md, "Locating special points").
TEST(ContinuationLocation, MagneticBCornerExtremaAreLocatedWithoutStallingOffTheArc) {
  setenv("SWIMCONT_PLUGIN_PATH", SWIMCONT_BUILD_PLUGIN_DIR, 0);
  const fs::path out = fs::temp_directory_path() / ("location_test_" + std::to_string(::getpid()));
  const std::string job = std::string(SWIMCONT_SOURCE_DIR) + "/examples/magnetic_b_continue.yaml";
  const std::string output = out.string();
  const char* argv[] = {"swimcont", "continue", job.c_str(), "--output", output.c_str(),
                        "--force",  "--quiet",  "--threads", "1"};
  const UseCount fold0 = count(CorrectionUse::fold), extremum0 = count(CorrectionUse::extremum);
  ASSERT_EQ(app::swimcont_main(static_cast<int>(std::size(argv)), argv), 0);
  const UseCount fold = since(fold0, CorrectionUse::fold), extremum = since(extremum0, CorrectionUse::extremum);
  EXPECT_EQ(fold.locations, 2);
  EXPECT_EQ(extremum.locations, 16);
  EXPECT_LE(extremum.trials, 200);  // 134 (270 before)
  EXPECT_LE(extremum.iterations, 900);  // 654 (2118 before)
  EXPECT_LE(fold.iterations, 800);  // 1184 with the folds exempt from the rule, 1180 before it

  // The points: two folds (one per mirror-image branch, so at the same b), each at the b of
  // the extrema located at its corner by other test functions, within the location tolerance.
  std::ifstream in(out / "special_points.json");
  ASSERT_TRUE(in);
  const nlohmann::json specials = nlohmann::json::parse(in);
  std::vector<double> folds, corner_extrema;
  for (const auto& s : specials) {
    const double b = s.at("parameters").at("b").get<double>();
    if (s.at("type") == "fold") folds.push_back(b);
    if (s.at("type") == "extremum" && std::abs(b - 2.112) < 1e-3) corner_extrema.push_back(b);
  }
  ASSERT_EQ(folds.size(), 2u);
  ASSERT_EQ(corner_extrema.size(), 4u);
  const double tolerance = ContinuationSettings{}.locate_tolerance;
  EXPECT_NEAR(folds[0], folds[1], tolerance);
  for (double b : corner_extrema) EXPECT_NEAR(b, folds[0], tolerance);
  fs::remove_all(out);
}

}  // namespace
}  // namespace swimcont

// The sweep engine (api/sweep.hpp) through the library alone: the cells of ranges and grids, a
// cell result's bytes, a failing cell recorded with its typed reason, and the same results on
// one thread as on three whatever the finishing order.
#include "api/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace swimcont {
namespace {

LoadedModel duffing() {
  ModelSpec spec;
  spec.plugin = "duffing";
  spec.search_path = {SWIMCONT_BUILD_PLUGIN_DIR};
  return load_model(spec);
}

TEST(SweepCells, RangesKeepTheirEndsAndLogRangesAreGeometric) {
  const auto lin = sweep_range(0.5, 2.0, 4, SweepScale::linear);
  ASSERT_EQ(lin.size(), 4u);
  EXPECT_EQ(lin.front(), 0.5);
  EXPECT_EQ(lin.back(), 2.0);
  EXPECT_NEAR(lin[1], 1.0, 1e-15);
  const auto lg = sweep_range(1e-3, 1.0, 4, SweepScale::log);
  EXPECT_EQ(lg.front(), 1e-3);
  EXPECT_EQ(lg.back(), 1.0);
  EXPECT_NEAR(lg[1], 1e-2, 1e-15);
  EXPECT_NEAR(lg[2], 1e-1, 1e-14);
  EXPECT_EQ(sweep_range(3.0, 3.0, 1, SweepScale::linear), std::vector<double>{3.0});
  EXPECT_THROW(sweep_range(1, 2, 0, SweepScale::linear), SettingsError);
  EXPECT_THROW(sweep_range(2, 1, 3, SweepScale::linear), SettingsError);
  EXPECT_THROW(sweep_range(0, 1, 3, SweepScale::log), SettingsError);
}

TEST(SweepCells, GridHasTheLastParameterFastestAndZipPairs) {
  const std::vector<OuterParameter> outer{{"a", {1, 2}}, {"b", {10, 20, 30}}};
  const auto grid = sweep_cells(outer, SweepCombination::grid);
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(sweep_cell_count(outer, SweepCombination::grid), 6.0);
  EXPECT_EQ(grid[0].values, (std::vector<double>{1, 10}));
  EXPECT_EQ(grid[1].values, (std::vector<double>{1, 20}));
  EXPECT_EQ(grid[5].values, (std::vector<double>{2, 30}));
  for (size_t k = 0; k < grid.size(); ++k) EXPECT_EQ(grid[k].index, static_cast<long>(k));
  EXPECT_THROW(sweep_cells(outer, SweepCombination::zip), SettingsError);
  const auto zip = sweep_cells({{"a", {1, 2}}, {"b", {10, 20}}}, SweepCombination::zip);
  ASSERT_EQ(zip.size(), 2u);
  EXPECT_EQ(zip[1].values, (std::vector<double>{2, 20}));
  EXPECT_THROW(sweep_cells({}, SweepCombination::grid), SettingsError);
}

TEST(SweepCells, AResultSurvivesItsBytesExactly) {
  CellResult r{CellStatus::failed, CellFailure::start_not_converged, "Newton, 3 iterations", {1.0 / 3.0, std::nan(""), -0.0, 1e-300},
               {{}, {0.1, 0.2}}, 1.25};
  const CellResult back = deserialise_cell_result(serialise(r));
  EXPECT_EQ(back.status, r.status);
  EXPECT_EQ(back.failure, r.failure);
  EXPECT_EQ(back.message, r.message);
  ASSERT_EQ(back.values.size(), 4u);
  EXPECT_EQ(back.values[0], r.values[0]);
  EXPECT_TRUE(std::isnan(back.values[1]));
  EXPECT_TRUE(std::signbit(back.values[2]));
  EXPECT_EQ(back.lists, r.lists);
  EXPECT_EQ(back.seconds, 1.25);
  std::string cut = serialise(r);
  cut.pop_back();
  EXPECT_THROW(deserialise_cell_result(cut), Error);
}

TEST(SweepCells, AFailingCellIsRecordedWithItsReason) {
  const LoadedModel m = duffing();
  SweepJob job;
  job.kind = SweepJobKind::orbit;
  job.start.transient_periods = 0;
  job.start.ntst = 2;
  job.start.ncol = 2;
  job.start.newton_max_iterations = 1;  // one Newton iteration from a far state: no orbit
  job.start.initial_state = Eigen::Vector2d(30.0, -30.0);
  const CellResult r = run_cell(*m.model, m.parameters, job);
  EXPECT_EQ(r.status, CellStatus::failed);
  EXPECT_EQ(r.failure, CellFailure::start_not_converged);
  EXPECT_EQ(r.values.size(), sweep_columns(*m.model, job).size());
  for (double v : r.values) EXPECT_TRUE(std::isnan(v));
}

// Three threads with a model each give every cell bit for bit what one thread gives.
TEST(SweepEngine, ThreeThreadsGiveTheResultsOfOne) {
  std::vector<LoadedModel> loaded;
  for (int i = 0; i < 3; ++i) loaded.push_back(duffing());
  SweepJob job;
  job.kind = SweepJobKind::orbit;
  job.start.transient_periods = 30;
  job.start.ntst = 30;
  const std::vector<SweepCell> cells =
      sweep_cells({{"A", {0.25, 0.5, 1.0}}, {"omega", sweep_range(0.6, 1.5, 3, SweepScale::linear)}}, SweepCombination::grid);
  const std::vector<int> outer{loaded[0].model->parameter_index("A"), loaded[0].model->parameter_index("omega")};
  std::vector<long> all;
  for (const auto& c : cells) all.push_back(c.index);
  auto run_with = [&](size_t threads) {
    std::map<long, CellResult> results;
    std::vector<long> order;
    std::vector<const Model*> models;
    for (size_t i = 0; i < threads; ++i) models.push_back(loaded[i].model.get());
    SweepControl control;
    control.on_result = [&](long k, const CellResult& r) {
      results[k] = r;
      order.push_back(k);
    };
    run_cells(models, job, loaded[0].parameters, outer, cells, all, control);
    EXPECT_EQ(order.size(), cells.size());
    return results;
  };
  const auto one = run_with(1), three = run_with(3);
  ASSERT_EQ(one.size(), cells.size());
  ASSERT_EQ(three.size(), cells.size());
  for (const auto& [k, r] : one) {
    EXPECT_EQ(r.status, CellStatus::completed) << k << ": " << r.message;
    EXPECT_EQ(r.values, three.at(k).values) << "cell " << k;
  }
}

// Once the stop flag is set no cell starts (the running ones finish: the CLI test of an
// interrupted sweep checks those); a stop before the first cell runs none.
TEST(SweepEngine, AStopStartsNoFurtherCell) {
  const LoadedModel m = duffing();
  SweepJob job;
  job.kind = SweepJobKind::orbit;
  job.start.transient_periods = 5;
  const std::vector<SweepCell> cells = sweep_cells({{"A", sweep_range(0.1, 1, 10, SweepScale::linear)}}, SweepCombination::grid);
  std::vector<long> all;
  for (const auto& c : cells) all.push_back(c.index);
  std::atomic<bool> stop{true};
  long reported = 0;
  SweepControl control;
  control.stop = &stop;
  control.on_result = [&](long, const CellResult&) { ++reported; };
  run_cells({m.model.get()}, job, m.parameters, {m.model->parameter_index("A")}, cells, all, control);
  EXPECT_EQ(reported, 0);
}

}  // namespace
}  // namespace swimcont

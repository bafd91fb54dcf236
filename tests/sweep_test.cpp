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
               {{}, {0.1, 0.2}}, 1.25, CellStart::cold, {}};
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
  EXPECT_EQ(back.start, CellStart::cold);
  r.start = CellStart::cold_fallback;
  r.start_state = {0.5, -1.0 / 7.0};
  const CellResult warm = deserialise_cell_result(serialise(r));
  EXPECT_EQ(warm.start, CellStart::cold_fallback);
  EXPECT_EQ(warm.start_state, r.start_state);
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

// The predecessor of a cell: the previous one along the last outer parameter of a grid (never
// across a row), the previous one of a zip, and none where a value changes by more than the step.
TEST(SweepWarmStarts, PredecessorsFollowTheRowsOfTheGrid) {
  const std::vector<OuterParameter> outer{{"a", {1, 2}}, {"b", {10, 12, 30}}};
  const auto grid = sweep_cells(outer, SweepCombination::grid);
  // b: 10 -> 12 changes by 2/12 (a warm start), 12 -> 30 by 18/30 (none at step 0.5).
  EXPECT_EQ(warm_start_predecessors(grid, outer, SweepCombination::grid, 0.5), (std::vector<long>{-1, 0, -1, -1, 3, -1}));
  EXPECT_EQ(warm_start_predecessors(grid, outer, SweepCombination::grid, 0.7), (std::vector<long>{-1, 0, 1, -1, 3, 4}));
  const std::vector<OuterParameter> zipped{{"a", {1, 1.1, 5}}, {"b", {10, 11, 12}}};
  EXPECT_EQ(warm_start_predecessors(sweep_cells(zipped, SweepCombination::zip), zipped, SweepCombination::zip, 0.5),
            (std::vector<long>{-1, 0, -1}));
}

// Warm starts on one thread, on three (the cells of a row finish in other orders relative to the
// other rows), and a second run of the last cells from the first run's start states (--resume):
// bit for bit the same; every cell with a predecessor started warm.
TEST(SweepWarmStarts, TheResultsDoNotDependOnTheThreadsOrAResume) {
  std::vector<LoadedModel> loaded;
  for (int i = 0; i < 3; ++i) loaded.push_back(duffing());
  SweepJob job;
  job.kind = SweepJobKind::orbit;
  job.start.transient_periods = 30;
  job.start.ntst = 30;
  job.warm_transient_periods = 1;
  // No fold at these A (a unique periodic orbit per cell: the warm and the cold start agree).
  const std::vector<OuterParameter> outer{{"A", {0.25, 0.5}}, {"omega", sweep_range(0.6, 1.5, 4, SweepScale::linear)}};
  const std::vector<SweepCell> cells = sweep_cells(outer, SweepCombination::grid);
  const std::vector<int> index{loaded[0].model->parameter_index("A"), loaded[0].model->parameter_index("omega")};
  const std::vector<long> predecessor = warm_start_predecessors(cells, outer, SweepCombination::grid, 0.5);
  auto run_with = [&](size_t threads, const std::vector<long>& pending, const std::vector<std::vector<double>>& before) {
    std::map<long, CellResult> results;
    std::vector<const Model*> models;
    for (size_t i = 0; i < threads; ++i) models.push_back(loaded[i].model.get());
    SweepControl control;
    control.predecessor = predecessor;
    control.finished_states = before;
    control.on_result = [&](long k, const CellResult& r) { results[k] = r; };
    run_cells(models, job, loaded[0].parameters, index, cells, pending, control);
    return results;
  };
  std::vector<long> all;
  for (const auto& c : cells) all.push_back(c.index);
  const auto one = run_with(1, all, {}), three = run_with(3, all, {});
  // The resume: cells 0 to 4 finished before; 5 starts warm from 4's state, read back.
  std::vector<std::vector<double>> before(cells.size());
  for (long k = 0; k < 5; ++k) before[static_cast<size_t>(k)] = one.at(k).start_state;
  const auto resumed = run_with(2, {5, 6, 7}, before);
  ASSERT_EQ(one.size(), cells.size());
  ASSERT_EQ(three.size(), cells.size());
  ASSERT_EQ(resumed.size(), 3u);
  int warm = 0;
  for (const auto& [k, r] : one) {
    EXPECT_EQ(r.status, CellStatus::completed) << k << ": " << r.message;
    // A cell with a predecessor starts warm, or falls back to its own start (cold_fallback).
    EXPECT_EQ(r.start == CellStart::cold, predecessor[static_cast<size_t>(k)] < 0) << "cell " << k;
    warm += r.start == CellStart::warm;
    EXPECT_EQ(r.start_state.size(), 2u);
    EXPECT_EQ(r.values, three.at(k).values) << "cell " << k;
    EXPECT_EQ(r.start_state, three.at(k).start_state) << "cell " << k;
    EXPECT_EQ(r.start, three.at(k).start) << "cell " << k;
    if (k >= 5) {
      EXPECT_EQ(r.values, resumed.at(k).values) << "cell " << k;
    }
  }
  EXPECT_GE(warm, 4);  // of the 6 with a predecessor
  // A warm start lands on the cold start's orbit: the same measures to Newton's tolerance (not
  // bit for bit: which is why the predecessor is fixed by the grid).
  std::map<long, CellResult> cold;
  SweepControl control;
  control.on_result = [&](long k, const CellResult& r) { cold[k] = r; };
  run_cells({loaded[0].model.get()}, job, loaded[0].parameters, index, cells, all, control);
  for (const auto& [k, r] : cold) {
    EXPECT_EQ(r.start, CellStart::cold);
    ASSERT_EQ(r.values.size(), one.at(k).values.size());
    for (size_t i = 0; i < r.values.size(); ++i)
      if (std::isfinite(r.values[i])) {
        EXPECT_NEAR(one.at(k).values[i], r.values[i], 1e-6 * (1 + std::abs(r.values[i]))) << k << " " << i;
      }
  }
}

}  // namespace
}  // namespace swimcont

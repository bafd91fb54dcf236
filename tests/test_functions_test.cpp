// The test-function interface of continuation/test_functions.hpp on hand-made steps: which
// tests a branch gets, in which order, and when each says that a step crosses its event. The
// numerics of location are tested on real branches in continuation_test.cpp and the examples.
// Also the order in which a step's located events are stored (stepper.hpp, storage_order).
#include "continuation/stepper.hpp"
#include "continuation/test_functions.hpp"
#include "core/collocation.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace swimcont::detail {
namespace {

std::unique_ptr<Model> duffing() {
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open("duffing"), {});
}

ContinuationSettings settings_with_everything() {
  ContinuationSettings s;
  s.zero_observables = {"mean_x"};
  s.extremum_observables = {"amplitude_x"};
  s.user_points = {1.0, 2.0};
  return s;
}

std::vector<SpecialPointType> types(const std::vector<std::unique_ptr<TestFunction>>& tests) {
  std::vector<SpecialPointType> out;
  for (const auto& t : tests) out.push_back(t->type());
  return out;
}

// A point with the given parameter and test inputs (no orbit: the tests below read only these).
PointState point(double lambda, TestInputs inputs) {
  PointState p;
  p.lambda = lambda;
  p.tests = std::move(inputs);
  p.point.u = Eigen::VectorXd::Ones(3);
  return p;
}

TEST(TestFunctions, AFullBranchHasEveryKindInLocationOrder) {
  using T = SpecialPointType;
  const auto tests = test_functions(settings_with_everything(), /*half_period=*/false);
  EXPECT_EQ(types(tests), (std::vector<T>{T::fold, T::branch_point, T::period_doubling, T::torus, T::zero,
                                          T::extremum, T::user, T::user}));
  EXPECT_EQ(tests[4]->observable(), "mean_x");
  EXPECT_EQ(tests[5]->observable(), "amplitude_x");
  // Detection switches all but the user points off.
  for (size_t i = 0; i < tests.size(); ++i) EXPECT_EQ(tests[i]->is_detection(), i < 6) << i;
}

TEST(TestFunctions, ASymmetricBranchHasPitchforksAndNoDoublingTest) {
  using T = SpecialPointType;
  const auto tests = test_functions(ContinuationSettings{}, /*half_period=*/true);
  EXPECT_EQ(types(tests), (std::vector<T>{T::fold, T::pitchfork, T::torus}));
}

TEST(TestFunctions, EachCrossesOnItsOwnSignChange) {
  const auto model = duffing();
  const CollocationSystem system(*model, CollocationMesh(4, 3), OrbitSymmetry::none);
  const ContinuationSettings settings = settings_with_everything();
  const auto tests = test_functions(settings, false);
  const TestFunction &fold = *tests[0], &branch = *tests[1], &doubling = *tests[2], &torus = *tests[3],
                     &user = *tests[6];
  TestInputs a{.fold = 1.0, .branch = 1.0, .doubling = 1.0, .unstable_pairs = 0, .pair_distance = -0.1,
               .pair_angle = kNaN, .zeros = {kNaN}, .extrema = {kNaN}};

  auto crossed = [&](const TestFunction& test, const PointState& x, const PointState& y) {
    return test.crossed(StepContext{x, y, system, settings, 1});
  };
  const PointState before = point(0.9, a);
  EXPECT_FALSE(crossed(fold, before, before));

  TestInputs b = a;
  b.branch = -1.0;  // a branch point alone
  EXPECT_TRUE(crossed(branch, before, point(0.95, b)));
  EXPECT_FALSE(crossed(fold, before, point(0.95, b)));
  b.fold = -1.0;  // with a fold on the same step: that is the fold
  EXPECT_TRUE(crossed(fold, before, point(0.95, b)));
  EXPECT_FALSE(crossed(branch, before, point(0.95, b)));

  TestInputs c = a;
  c.doubling = -2.0;
  EXPECT_TRUE(crossed(doubling, before, point(0.95, c)));
  EXPECT_FALSE(crossed(torus, before, point(0.95, c)));
  c.unstable_pairs = 1;  // a complex pair leaves the unit circle
  c.pair_distance = 0.1;
  EXPECT_TRUE(crossed(torus, before, point(0.95, c)));
  c.pair_distance = kNaN;  // no pair at the second point: nothing to locate on
  EXPECT_FALSE(crossed(torus, before, point(0.95, c)));

  // The user point at 1.0: crossed going up and going down, not by a step short of it; its
  // value is the distance in the parameter.
  EXPECT_TRUE(crossed(user, before, point(1.1, a)));
  EXPECT_TRUE(crossed(user, point(1.1, a), before));
  EXPECT_FALSE(crossed(user, before, point(0.99, a)));
  EXPECT_DOUBLE_EQ(user.value(point(1.25, a)), 0.25);
}

TEST(TestFunctions, ANonFiniteValueIsNoSignChange) {
  EXPECT_TRUE(sign_change(1.0, -1.0));
  EXPECT_FALSE(sign_change(1.0, 0.0));
  EXPECT_FALSE(sign_change(kNaN, -1.0));
  EXPECT_FALSE(sign_change(1.0, -std::numeric_limits<double>::infinity()));
}

// Events by arclength; those that coincide to 1e-9 of it in the order of their tests (found
// in that order), whichever rounding put first (the extrema of d and of V_bar at a fixed period).
TEST(StorageOrder, CoincidentEventsKeepTheOrderOfTheirTests) {
  EXPECT_EQ(storage_order({0.3, 0.1, 0.2}), (std::vector<size_t>{1, 2, 0}));
  EXPECT_EQ(storage_order({0.2 + 1e-16, 0.2, 0.05}), (std::vector<size_t>{2, 0, 1}));
  EXPECT_EQ(storage_order({0.2, 0.2 + 1e-16, 0.05}), (std::vector<size_t>{2, 0, 1}));
  // Apart by more than 1e-9 of the arclength: by arclength again.
  EXPECT_EQ(storage_order({0.2 + 1e-9, 0.2}), (std::vector<size_t>{1, 0}));
  EXPECT_EQ(storage_order({}), std::vector<size_t>{});
}

}  // namespace
}  // namespace swimcont::detail

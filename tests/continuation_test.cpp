// Pseudo-arclength continuation, special points and branch switching, each result checked
// against an independent computation (shooting with the variational equations) or against
// the paper's numbers with the tolerance they plausibly have.
#include "case4_setup.hpp"
#include "continuation/branch_switching.hpp"
#include "continuation/continuation.hpp"
#include "continuation/pitchfork_curve.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <iostream>

namespace swimcont {
namespace {

using swimcont_test::case4_parameters;
std::unique_ptr<Model> load(const std::string& name, std::vector<std::pair<std::string, int64_t>> options = {}) {
  return swimcont_test::load_build_plugin(name, std::move(options));
}

std::vector<const SpecialPoint*> of_type(const Branch& b, SpecialPointType type) {
  std::vector<const SpecialPoint*> out;
  for (const auto& sp : b.special_points)
    if (sp.type == type) out.push_back(&sp);
  return out;
}

// The smallest distance of an eigenvalue of `map` from `target`.
double distance_to_eigenvalue(const Eigen::MatrixXd& map, std::complex<double> target) {
  const Eigen::VectorXcd values = map.eigenvalues();
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < values.size(); ++i) best = std::min(best, std::abs(values[i] - target));
  return best;
}

class Case4Diagram : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = load("nlink", {{"links", 3}}).release();
    Eigen::VectorXd p = case4_parameters(*model_, 2.0);
    ContinuationSettings s;
    s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
    s.parameter = "omega";
    s.lower = 0.085;
    s.upper = 10.0;
    s.log_scale = true;
    s.ds = 0.05;
    s.ds_max = 0.3;
    s.user_points = {2.0};
    s.zero_observables = {"d", "delta_theta"};
    s.extremum_observables = {"d", "V_bar"};
    auto system = std::make_shared<CollocationSystem>(*model_, CollocationMesh(60, 4, 0.5), OrbitSymmetry::half_period);
    Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
    run_ = new ContinuationRun(*model_, p, s);
    // Both directions from omega = 2 make the whole symmetric branch.
    std::cout << "up: " << run_->trace(system, u).stop_message << "\n";
    ContinuationSettings down = s;
    down.direction = -1;
    down_run_ = new ContinuationRun(*model_, p, down);
    std::cout << "down: " << down_run_->trace(system, u).stop_message << "\n";
    // The down run learns the up run's pitchfork (omega = 8.77): its asymmetric branches, born at
    // 1.17, end on it exactly; the up run's, born at 8.77, locate their end at 1.17 themselves.
    for (const auto& sp : run_->branches().front().special_points)
      if (sp.type == SpecialPointType::pitchfork) down_run_->add_known_pitchfork(sp);
    for (ContinuationRun* r : {run_, down_run_}) {
      const auto specials = r->branches().front().special_points;
      for (const auto& sp : specials)
        if (sp.type == SpecialPointType::pitchfork) r->switch_at(sp);
      for (const auto& b : r->branches())
        std::cout << "branch " << b.id << " (" << b.points.size() << " points): " << b.stop_message << "\n";
    }
  }
  static void TearDownTestSuite() {
    delete run_;
    delete down_run_;
    delete model_;
  }
  static std::vector<const SpecialPoint*> pitchforks() {
    std::vector<const SpecialPoint*> out;
    for (ContinuationRun* r : {run_, down_run_}) {
      auto found = of_type(r->branches().front(), SpecialPointType::pitchfork);
      out.insert(out.end(), found.begin(), found.end());
    }
    std::sort(out.begin(), out.end(), [](auto a, auto b) { return a->point.p[0] < b->point.p[0]; });
    return out;
  }
  static inline Model* model_ = nullptr;
  static inline ContinuationRun* run_ = nullptr;
  static inline ContinuationRun* down_run_ = nullptr;
};

TEST_F(Case4Diagram, TwoSupercriticalPitchforksWhereThePaperHasThem) {
  const auto pf = pitchforks();
  ASSERT_EQ(pf.size(), 2u);
  const int w = model_->parameter_index("omega");
  const double low = pf[0]->point.p[w], high = pf[1]->point.p[w];
  std::cout << "case 4 pitchforks: omega = " << std::setprecision(10) << low << ", " << high << "\n";
  // Paper: 1.16 < omega < 8.77 (scan); an independent computation puts the lower at 1.1715.
  EXPECT_NEAR(low, 1.1715, 5e-4);
  EXPECT_NEAR(high, 8.77, 0.01);
  for (const auto* p : pf) EXPECT_EQ(p->criticality, "supercritical");
}

TEST_F(Case4Diagram, PitchforksAreHalfMapMultipliersMinusOneByShooting) {
  // Independent check: at the located omega, shooting on the half-period map (variational
  // equations) has an eigenvalue of DP at -1 (docs/theory.md section 5).
  for (const auto* pf : pitchforks()) {
    const Eigen::VectorXd z0 = pf->point.system->evaluate(pf->point.u, 0.0);
    const ShootingResult shot = shoot_periodic_orbit(*model_, pf->point.p, z0, OrbitSymmetry::half_period);
    ASSERT_TRUE(shot.converged);
    EXPECT_LT((shot.initial_state - z0).norm(), 1e-7);
    EXPECT_LT(distance_to_eigenvalue(shot.map_jacobian, -1.0), 1e-6);
  }
}

TEST_F(Case4Diagram, SymmetricOrbitUnstableExactlyBetweenThePitchforks) {
  const auto pf = pitchforks();
  ASSERT_EQ(pf.size(), 2u);
  const int w = model_->parameter_index("omega");
  int checked = 0;
  for (ContinuationRun* r : {run_, down_run_})
    for (const auto& pt : r->branches().front().points) {
      const double omega = pt.p[w];
      if (std::abs(omega - pf[0]->point.p[w]) < 1e-3 || std::abs(omega - pf[1]->point.p[w]) < 1e-3) continue;
      const bool inside = omega > pf[0]->point.p[w] && omega < pf[1]->point.p[w];
      EXPECT_EQ(pt.stable, !inside) << "omega = " << omega;
      ++checked;
    }
  EXPECT_GT(checked, 30);
}

TEST_F(Case4Diagram, AsymmetricOrbitsAtOmega2PassNearThePaperInitialConditions) {
  // Paper, case 4: the two asymmetric solutions start at (0.166, 0.0702) and (-1.975, 0.028).
  std::vector<Eigen::VectorXd> starts;
  const int w = model_->parameter_index("omega");
  for (ContinuationRun* r : {run_, down_run_})
    for (const auto& b : r->branches()) {
      if (b.symmetry != OrbitSymmetry::none) continue;
      EXPECT_EQ(b.stop, StopReason::meets_symmetric_branch) << b.stop_message;
      for (const auto& sp : b.special_points)
        if (sp.type == SpecialPointType::user && std::abs(sp.point.p[w] - 2.0) < 1e-12)
          starts.push_back(sp.point.system->evaluate(sp.point.u, 0.0));
    }
  ASSERT_GE(starts.size(), 2u);
  auto near = [&](double a, double b) {
    for (const auto& z : starts)
      if (std::abs(z[0] - a) < 2e-3 && std::abs(z[1] - b) < 2e-3) return true;
    return false;
  };
  EXPECT_TRUE(near(0.166, 0.0702));
  EXPECT_TRUE(near(-1.975, 0.028));
}

TEST_F(Case4Diagram, AsymmetricBranchesAreStableNearTheirPitchforks) {
  for (ContinuationRun* r : {run_, down_run_})
    for (const auto& b : r->branches()) {
      if (b.symmetry != OrbitSymmetry::none || b.points.size() < 3) continue;
      EXPECT_TRUE(b.points[1].stable);
      EXPECT_NE(b.points[1].measures.get("delta_theta"), 0.0);  // asymmetric: it swims on an arc
    }
}

// Where the asymmetric branches meet the symmetric one. Down run (the pitchfork at 8.77 known):
// the last point is that pitchfork's orbit, exactly symmetric, with the full-period multiplier
// +1 (eig(DP) = -1). Up run (the pitchfork at 1.17 not known to it): the end located as the
// fold of the asymmetric branch on the symmetric set, within 1e-6 of the pitchfork. The same
// branches traced both ways pass through the same orbits at the user point omega = 2.
TEST_F(Case4Diagram, AsymmetricBranchesEndOnThePitchforks) {
  const auto found = pitchforks();
  ASSERT_EQ(found.size(), 2u);
  const double lower = found[0]->point.p[model_->parameter_index("omega")];
  const double upper = found[1]->point.p[model_->parameter_index("omega")];
  const int omega = model_->parameter_index("omega");
  std::vector<Eigen::VectorXd> at_2[2];
  for (int r = 0; r < 2; ++r) {
    const ContinuationRun* run = r == 0 ? run_ : down_run_;
    int asymmetric = 0;
    for (const auto& b : run->branches()) {
      if (b.symmetry != OrbitSymmetry::none) continue;
      ++asymmetric;
      const BranchPoint& end = b.points.back();
      EXPECT_EQ(b.stop, StopReason::meets_symmetric_branch) << b.stop_message;
      if (r == 1) {
        EXPECT_EQ(end.p[omega], upper) << "the end is the known pitchfork itself";
        EXPECT_LT(asymmetry(*end.system, end.u), 1e-12);
        double nearest = std::numeric_limits<double>::infinity();
        for (Eigen::Index i = 0; i < end.multipliers.values.size(); ++i)
          nearest = std::min(nearest, std::abs(end.multipliers.values[i] - 1.0));
        EXPECT_LT(nearest, 1e-6) << end.multipliers.values.transpose();
      } else {
        EXPECT_NEAR(end.p[omega], lower, 1e-6 * lower);
      }
      for (const auto& sp : b.special_points)
        if (sp.type == SpecialPointType::user) at_2[r].push_back(sp.point.system->evaluate(sp.point.u, 0.0));
    }
    EXPECT_EQ(asymmetric, 2) << (r == 0 ? "up" : "down") << " run";
  }
  ASSERT_EQ(at_2[0].size(), 2u);
  ASSERT_EQ(at_2[1].size(), 2u);
  for (const auto& z : at_2[0]) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& w : at_2[1]) best = std::min(best, (z - w).lpNorm<Eigen::Infinity>());
    EXPECT_LT(best, 1e-8) << "z(0) = " << z.transpose();
  }
}

// The two branches switched onto at a pitchfork come in a fixed order (docs/theory.md section
// 8): first the one along which the mean of phi_1 rises. The null vector's sign from inverse
// iteration alone follows rounding, so either order would otherwise be a coin flip; and the
// orientation is the same for a null vector and its negative.
TEST_F(Case4Diagram, SwitchedBranchesComeFirstWithTheMeanOfTheFirstStateRising) {
  int pairs = 0;
  for (const ContinuationRun* run : {run_, down_run_}) {
    std::vector<const Branch*> switched;
    for (const auto& b : run->branches())
      if (b.symmetry == OrbitSymmetry::none) switched.push_back(&b);
    ASSERT_EQ(switched.size(), 2u);
    ASSERT_GE(switched[0]->points.size(), 2u);
    ASSERT_GE(switched[1]->points.size(), 2u);
    EXPECT_GT(switched[0]->points[1].measures.mean_state[0], 1e-3);
    EXPECT_LT(switched[1]->points[1].measures.mean_state[0], -1e-3);
    const CollocationSystem& full = *switched[0]->points[0].system;
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(full.size() + 1, -1.0, 2.0);  // mean of each state > 0
    Eigen::VectorXd minus_x = -x;
    detail::orient_symmetry_breaking(full, x);
    detail::orient_symmetry_breaking(full, minus_x);
    EXPECT_EQ(x, minus_x);
    EXPECT_LT(x[0], 0.0) << "a rising mean of the first state keeps its sign";
    ++pairs;
  }
  EXPECT_EQ(pairs, 2);
}

// The pitchfork curve in (omega, k_1) (Fig. 9), from the lower case-4 pitchfork (k_1 = 0.01,
// omega = 1.1715) towards larger k_1: it passes through the tip (its largest k_1, where the
// two pitchforks of a run in omega meet) and comes back down through the upper pitchfork. The
// independent check: one-parameter continuations in omega at k_1 = 0.006 and 0.013 locate their
// pitchforks where the curve crosses those k_1 (interpolated between its points).
TEST_F(Case4Diagram, PitchforkCurveInKOneMatchesOneParameterRuns) {
  const auto found = pitchforks();
  ASSERT_EQ(found.size(), 2u);
  PitchforkCurveSettings s;
  s.first = "omega";
  s.second = "k_1";
  s.first_log = true;
  s.first_lower = 0.2;
  s.first_upper = 50.0;
  s.second_lower = 0.005;
  s.second_upper = 0.02;
  // Both ways from the start: up in k_1 to the tip and down the other side, and down in k_1.
  const PitchforkCurve up = follow_pitchfork(*model_, *found[0], s, +1);
  const PitchforkCurve down = follow_pitchfork(*model_, *found[0], s, -1);
  std::cout << "up: " << up.points.size() << " points, " << up.stop_message << "; down: " << down.points.size()
            << " points, " << down.stop_message << "\n";
  ASSERT_GT(up.points.size(), 10u);
  ASSERT_GT(down.points.size(), 3u);
  EXPECT_EQ(up.stop, StopReason::range_end) << up.stop_message;
  EXPECT_EQ(down.stop, StopReason::range_end) << down.stop_message;
  PitchforkCurve curve;  // the whole curve, from the low end of `down` to the end of `up`
  curve.points.assign(down.points.rbegin(), down.points.rend());
  curve.points.insert(curve.points.end(), up.points.begin() + 1, up.points.end());
  for (const auto& pt : curve.points) EXPECT_LT(std::abs(pt.test), 1e-8) << "det(I + DP) at a curve point";
  const int omega = model_->parameter_index("omega"), k1 = model_->parameter_index("k_1");
  ASSERT_EQ(up.turning_points.size(), 1u) << "the tip";
  ASSERT_TRUE(down.turning_points.empty());
  const double tip_k = up.turning_points[0][k1], tip_omega = up.turning_points[0][omega];
  double largest = 0.0;
  for (const auto& pt : curve.points) largest = std::max(largest, pt.p[k1]);
  std::cout << "tip: k_1 = " << tip_k << " at omega = " << tip_omega << " (largest k_1 of a point " << largest << ")\n";
  EXPECT_GE(tip_k, largest);
  EXPECT_GT(tip_k, 0.0140);  // a run in omega at k_1 = 0.0140 has two pitchforks,
  EXPECT_LT(tip_k, 0.0141);  // at 0.0141 none (docs/paper-reproduction.md)
  // The independent check: at the exact k_1 of curve points near k_1 = 0.006 and 0.013, on
  // either side of the tip, a one-parameter continuation in omega locates a pitchfork at the
  // point's omega.
  for (double value : {0.006, 0.013})
    for (int side : {-1, +1}) {
      const PitchforkCurvePoint* nearest = nullptr;
      for (const auto& pt : curve.points)
        if ((pt.p[omega] - tip_omega) * side > 0 &&
            (!nearest || std::abs(pt.p[k1] - value) < std::abs(nearest->p[k1] - value)))
          nearest = &pt;
      ASSERT_NE(nearest, nullptr);
      Eigen::VectorXd p = case4_parameters(*model_, 2.0);
      p[k1] = nearest->p[k1];
      ContinuationSettings c;
      c.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
      c.ds_max = 0.5;
      c.parameter = "omega";
      c.lower = 0.3;
      c.upper = 30.0;
      c.log_scale = true;
      auto system = std::make_shared<CollocationSystem>(*model_, CollocationMesh(50, 4, 0.5), OrbitSymmetry::half_period);
      const Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
      double best = std::numeric_limits<double>::infinity();
      for (int direction : {+1, -1}) {
        c.direction = direction;
        ContinuationRun run(*model_, p, c);
        for (const auto* sp : of_type(run.trace(system, u), SpecialPointType::pitchfork))
          best = std::min(best, std::abs(sp->point.p[omega] - nearest->p[omega]) / nearest->p[omega]);
      }
      std::cout << "curve point k_1 = " << nearest->p[k1] << ", omega = " << nearest->p[omega]
                << ": one-parameter pitchfork within " << best << " (relative)\n";
      EXPECT_LT(best, 1e-6);
    }
}

// Case 4 without springs (k_1 = k_2 = 0): the swimmer does not move, d and V_bar are rounding
// noise (~1e-15) along the whole branch. Their sign changes are not zeros or extrema
// (docs/theory.md section 7, rounding); before the significance rule the branch reported 86.
TEST(Continuation, RoundingNoiseOfAnObservableHasNoZerosOrExtrema) {
  auto model = load("nlink", {{"links", 3}});
  Eigen::VectorXd p = case4_parameters(*model, 2.0);
  p[model->parameter_index("k_1")] = 0.0;
  p[model->parameter_index("k_2")] = 0.0;
  ContinuationSettings s;
  s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  s.ds_max = 0.5;
  s.parameter = "omega";
  s.lower = 0.085;
  s.upper = 10.0;
  s.log_scale = true;
  s.zero_observables = {"d", "delta_theta"};
  s.extremum_observables = {"d", "V_bar"};
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(50, 4, 0.5), OrbitSymmetry::half_period);
  const Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 5);
  size_t points = 0;
  for (int direction : {+1, -1}) {
    s.direction = direction;
    ContinuationRun run(*model, p, s);
    const Branch& b = run.trace(system, u);
    EXPECT_EQ(b.stop, StopReason::range_end) << b.stop_message;
    points += b.points.size();
    double largest_d = 0.0;
    for (const auto& pt : b.points) largest_d = std::max(largest_d, std::abs(pt.measures.get("d")));
    EXPECT_LT(largest_d, 1e-12);  // the premise: d is noise here
    for (const auto& sp : b.special_points) {
      EXPECT_NE(sp.type, SpecialPointType::zero) << sp.observable << " at omega = " << sp.point.p[0];
      EXPECT_NE(sp.type, SpecialPointType::extremum) << sp.observable << " at omega = " << sp.point.p[0];
    }
  }
  EXPECT_GT(points, 20u);
}

TEST(Continuation, DuffingFoldsHaveAMultiplierOneByShooting) {
  auto model = load("duffing");
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("c")] = 0.1;
  p[model->parameter_index("b")] = 1.0;
  p[model->parameter_index("A")] = 2.5;
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(40, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 100);
  ContinuationSettings s;
  s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  s.parameter = "omega";
  s.lower = 0.5;
  s.upper = 5.0;
  s.ds = 0.05;
  s.ds_max = 0.2;
  ContinuationRun run(*model, p, s);
  const Branch& b = run.trace(system, u);
  const auto folds = of_type(b, SpecialPointType::fold);
  ASSERT_EQ(folds.size(), 2u) << b.stop_message;
  for (const auto* f : folds) {
    const Eigen::VectorXd z0 = f->point.system->evaluate(f->point.u, 0.0);
    const ShootingResult shot = shoot_periodic_orbit(*model, f->point.p, z0, OrbitSymmetry::half_period);
    ASSERT_TRUE(shot.converged);
    // A fold of a symmetric orbit: DP has the eigenvalue +1 (docs/theory.md section 5).
    EXPECT_LT(distance_to_eigenvalue(shot.map_jacobian, 1.0), 1e-6);
    EXPECT_NE(f->stable_before, f->stable_after);
  }
}

TEST(Continuation, NewtonFailureHalvesTheStepThenStopsWithTheBranchSaved) {
  // The model throws for omega > 1.5: every step past it fails, the step is halved down to
  // ds_min, and the run ends cleanly with the branch so far and the reason.
  auto model = load("failing_oscillator");
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("fail_above")] = 1.5;
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(20, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 100);
  ContinuationSettings s;
  s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  s.ds_max = 0.5;
  s.parameter = "omega";
  s.lower = 0.5;
  s.upper = 3.0;
  s.ds = 0.05;
  s.ds_min = 1e-4;
  ContinuationRun run(*model, p, s);
  const Branch& b = run.trace(system, u);
  EXPECT_EQ(b.stop, StopReason::step_below_minimum) << b.stop_message;
  EXPECT_NE(b.stop_message.find("ds_min"), std::string::npos) << b.stop_message;
  ASSERT_GE(b.points.size(), 3u);
  EXPECT_EQ(b.points.back().label_type, "end");
  EXPECT_LE(b.points.back().p[0], 1.5);
  EXPECT_GT(b.points.back().p[0], 1.5 - 1e-3);  // it got as close as the minimum step allows
}

TEST(Continuation, UserPointsAreSampledExactly) {
  auto model = load("linear_oscillator");
  Eigen::VectorXd p = model->default_parameters();
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(20, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 100);
  ContinuationSettings s;
  s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  s.ds_max = 0.5;
  s.parameter = "omega";
  s.lower = 0.5;
  s.upper = 2.0;
  s.user_points = {1.25, 1.5};
  ContinuationRun run(*model, p, s);
  const Branch& b = run.trace(system, u);
  const auto users = of_type(b, SpecialPointType::user);
  ASSERT_EQ(users.size(), 2u);
  for (const auto* sp : users) {
    const double omega = sp->point.p[0];
    EXPECT_TRUE(omega == 1.25 || omega == 1.5);
    // The exact amplitude A / |k - w^2 + i c w| of x.
    const double c = p[1], k = p[2], A = p[3];
    const double amplitude = A / std::abs(std::complex<double>(k - omega * omega, c * omega));
    EXPECT_NEAR(sp->point.measures.get("amplitude_x"), amplitude, 1e-9);
  }
  EXPECT_EQ(b.points.back().p[0], 2.0);
  EXPECT_EQ(b.stop, StopReason::range_end) << b.stop_message;
  EXPECT_NE(b.stop_message.find("upper bound"), std::string::npos);
}

}  // namespace
}  // namespace swimcont

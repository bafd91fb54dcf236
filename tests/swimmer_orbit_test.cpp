// Periodic orbits of the three-link swimmer (plugin `nlink`): collocation against shooting
// (Newton on the period map, docs/theory.md section 1) and the Floquet multipliers from condensation
// against the variational equations, for the paper's case 4 (symmetric unstable orbit and
// an asymmetric stable one at omega = 2) and case 1 (symmetric stable orbit).
#include "core/collocation.hpp"
#include "core/floquet.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

namespace swimcont {
namespace {

std::unique_ptr<Model> load_swimmer() {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open("nlink"), {{"links", 3}});
}

Eigen::VectorXd parameters(const Model& model, const std::vector<std::pair<const char*, double>>& values) {
  Eigen::VectorXd p = model.default_parameters();
  for (const auto& [name, value] : values) p[model.parameter_index(name)] = value;
  return p;
}

// Paper eq. (case 4): one active joint with a soft spring, one passive joint.
Eigen::VectorXd case4(const Model& model) {
  return parameters(model, {{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}, {"omega", 2.0}});
}
// Paper eq. (case 1): two identical active-elastic joints, torques a quarter period apart.
Eigen::VectorXd case1(const Model& model) {
  return parameters(model, {{"A_1", 0.5}, {"A_2", 0.5}, {"k_1", 1.0}, {"k_2", 1.0}, {"omega", 1.0},
                            {"gamma_2", std::numbers::pi / 2}});
}

const IntegratorOptions kTight{1e-13, 1e-14, 1e-4};

struct OrbitComparison {
  double initial_state = 0.0;    // |z_coll(0) - z_shoot(0)|_inf
  double along_orbit = 0.0;      // max over s of |z_coll(s) - z_flow(s)|_inf
  double multipliers = 0.0;      // max |mu_coll - mu_variational|
  FloquetMultipliers collocation_multipliers;
};

// Solves the orbit by collocation from a rough guess (the flow of `guess` over the span,
// not on the orbit) and by shooting from the same guess, and compares them.
OrbitComparison compare_with_shooting(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& guess,
                                      OrbitSymmetry symmetry, int ntst, int ncol) {
  const double period = model.period(p);
  const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
  ShootingOptions shooting_options;
  shooting_options.tolerance = 1e-13;
  shooting_options.integrator = kTight;
  const ShootingResult shot = shoot_periodic_orbit(model, p, guess, symmetry, shooting_options);
  EXPECT_TRUE(shot.converged);

  CollocationSystem system(model, CollocationMesh(ntst, ncol, span), symmetry);
  Eigen::VectorXd u = system.discretise([&](double s) {
    return s == 0.0 ? guess : integrate_flow(model, p, guess, 0.0, s * period, false).state;
  });
  const NewtonReport report = solve_collocation(system, p, u, {1e-12, 30});
  EXPECT_TRUE(report.converged) << "residual " << report.residual_norm;

  OrbitComparison result;
  result.initial_state = (system.evaluate(u, 0.0) - shot.initial_state).lpNorm<Eigen::Infinity>();
  // Along the whole period (beyond the span by the symmetry), against the flow of z_shoot(0).
  std::vector<double> times;
  for (int q = 0; q <= 97; ++q) times.push_back(period * q / 97.0);
  Eigen::VectorXd y = shot.initial_state;
  OdeSystem rhs = [&](double t, const double* z, double* f) { model.rhs(t, z, p.data(), f); };
  integrate(rhs, y, times, [&](double t, const Eigen::VectorXd& z) {
    result.along_orbit = std::max(result.along_orbit, (system.evaluate(u, t / period) - z).lpNorm<Eigen::Infinity>());
  }, kTight);

  const Eigen::MatrixXd map = system.period_map_jacobian(u, p);
  result.collocation_multipliers =
      symmetry == OrbitSymmetry::none ? floquet_multipliers(map) : floquet_multipliers_from_half_map(map);
  // The reference: the full-period monodromy from the variational equations.
  const Flow flow = integrate_flow(model, p, shot.initial_state, 0.0, period, true, kTight);
  const FloquetMultipliers reference = floquet_multipliers(flow.sensitivity);
  for (int i = 0; i < reference.values.size(); ++i)
    result.multipliers =
        std::max(result.multipliers, std::abs(result.collocation_multipliers.values[i] - reference.values[i]));
  std::cout << "  z(0) = " << shot.initial_state.transpose() << ", multipliers "
            << result.collocation_multipliers.values.transpose() << "\n  |dz(0)| " << result.initial_state
            << ", max |dz(s)| " << result.along_orbit << ", |dmu| " << result.multipliers << " (NTST " << ntst
            << ", NCOL " << ncol << ")\n";
  return result;
}

class SwimmerOrbit : public ::testing::Test {
 protected:
  void SetUp() override {
    // The nlink plugin is built with the tests: failing to load it is a failure, not a skip.
    ASSERT_NO_THROW(model_ = load_swimmer());
  }
  std::unique_ptr<Model> model_;
};

// Tolerance 1e-8 for the orbit (at s = 0 and along the orbit) and the multipliers, at the
// default NCOL 4 with NTST 100 per period (50 on the half period): measured errors are
// ~1e-14 at s = 0 (a mesh point, superconvergent), <= 1e-9 along the orbit (interior
// points, h^5), ~1e-13 in the multipliers.
constexpr double kOrbitTolerance = 1e-8;

TEST_F(SwimmerOrbit, Case4SymmetricUnstableOrbitAtOmega2) {
  const Eigen::VectorXd p = case4(*model_);
  const Eigen::Vector2d guess(-1.154, 0.048);  // paper, section 3
  const OrbitComparison c = compare_with_shooting(*model_, p, guess, OrbitSymmetry::half_period, 50, 4);
  EXPECT_LT(c.initial_state, kOrbitTolerance);
  EXPECT_LT(c.along_orbit, kOrbitTolerance);
  EXPECT_LT(c.multipliers, kOrbitTolerance);
  // Unstable between the two pitchforks (1.16 < omega < 8.77 in the paper), through a real
  // half-map eigenvalue below -1 (the symmetry-breaking one, docs/theory.md section 5).
  EXPECT_FALSE(c.collocation_multipliers.stable());
  EXPECT_LT(c.collocation_multipliers.map_eigenvalues[0].real(), -1.0);
  EXPECT_NEAR(c.collocation_multipliers.map_eigenvalues[0].imag(), 0.0, 1e-12);
}

TEST_F(SwimmerOrbit, Case4AsymmetricStableOrbitAtOmega2) {
  const Eigen::VectorXd p = case4(*model_);
  const Eigen::Vector2d guess(0.166, 0.0702);  // paper, section 3
  const OrbitComparison c = compare_with_shooting(*model_, p, guess, OrbitSymmetry::none, 100, 4);
  EXPECT_LT(c.initial_state, kOrbitTolerance);
  EXPECT_LT(c.along_orbit, kOrbitTolerance);
  EXPECT_LT(c.multipliers, kOrbitTolerance);
  EXPECT_TRUE(c.collocation_multipliers.stable());  // paper, Fig. 4: the swimmer converges to it
}

TEST_F(SwimmerOrbit, Case1SymmetricStableOrbit) {
  const Eigen::VectorXd p = case1(*model_);
  // A rough guess: the state after a few periods of simulation from rest.
  const Flow settle = integrate_flow(*model_, p, Eigen::Vector2d(0.0, 0.0), 0.0, 3 * model_->period(p), false);
  const OrbitComparison half = compare_with_shooting(*model_, p, settle.state, OrbitSymmetry::half_period, 50, 4);
  EXPECT_LT(half.initial_state, kOrbitTolerance);
  EXPECT_LT(half.along_orbit, kOrbitTolerance);
  EXPECT_LT(half.multipliers, kOrbitTolerance);
  EXPECT_TRUE(half.collocation_multipliers.stable());  // paper, Fig. 2
  // The full-period formulation finds the same (symmetric) orbit.
  const OrbitComparison full = compare_with_shooting(*model_, p, settle.state, OrbitSymmetry::none, 100, 4);
  EXPECT_LT(full.initial_state, kOrbitTolerance);
  EXPECT_LT(full.multipliers, kOrbitTolerance);
}


// The mesh error estimate (estimate_mesh_error: AUTO-07p's jumps of the NCOL-th derivative
// times the Gauss nodes' interpolation constant) against the true error of the orbit, max
// over s of |z_coll(s) - z_flow(s)|, on case 4's symmetric orbits at omega = 2, 0.2 and 0.085
// (phi_1 swings 4 and 9 rad), on uniform and adapted meshes, NCOL 3 and 4, from under- to
// well-resolved.
// Measured ratios estimate / error: 0.22 .. 5.5 (the smallest on the under-resolved NTST 12
// meshes at omega = 0.085, where the error is 0.1 to 0.4); the continuation's automatic NTST
// relies on it being within a factor 10.
TEST_F(SwimmerOrbit, MeshErrorEstimateTracksTheTrueError) {
  Eigen::VectorXd p = case4(*model_);
  Eigen::Vector2d z0(-1.154, 0.048);
  for (double omega : {2.0, 0.2, 0.085}) {
    p[model_->parameter_index("omega")] = omega;
    ShootingOptions shooting_options;
    shooting_options.tolerance = 1e-13;
    shooting_options.integrator = kTight;
    const ShootingResult shot = shoot_periodic_orbit(*model_, p, z0, OrbitSymmetry::half_period, shooting_options);
    ASSERT_TRUE(shot.converged) << "omega " << omega;
    z0 = shot.initial_state;
    const double period = model_->period(p);
    // The flow through the shooting solution, sampled at the nodes in one pass.
    auto flow_guess = [&](const CollocationSystem& system) {
      return orbit_from_initial_state(system, p, shot.initial_state, 0, kTight);
    };
    for (int ncol : {3, 4}) {
      for (int ntst : {12, 50}) {
        CollocationSystem system(*model_, CollocationMesh(ntst, ncol, 0.5), OrbitSymmetry::half_period);
        for (int pass = 0; pass < 2; ++pass) {
          if (pass == 1) system = CollocationSystem(*model_, adapt_mesh(system, flow_guess(system), ntst),
                                                    OrbitSymmetry::half_period);
          Eigen::VectorXd u = flow_guess(system);
          ASSERT_TRUE(solve_collocation(system, p, u, {1e-12, 30}).converged);
          double error = 0.0;
          std::vector<double> times;
          for (int q = 0; q <= 397; ++q) times.push_back(0.5 * period * q / 397.0);
          Eigen::VectorXd y = shot.initial_state;
          OdeSystem rhs = [&](double t, const double* z, double* f) { model_->rhs(t, z, p.data(), f); };
          integrate(rhs, y, times, [&](double t, const Eigen::VectorXd& z) {
            error = std::max(error, (system.evaluate(u, t / period) - z).lpNorm<Eigen::Infinity>());
          }, kTight);
          const MeshErrorEstimate estimate = estimate_mesh_error(system, u);
          std::cout << "omega " << omega << " NCOL " << ncol << " NTST " << ntst << (pass ? " adapted" : " uniform")
                    << ": error " << error << ", estimate " << estimate.error << " (ratio "
                    << estimate.error / error << "), nonuniformity " << estimate.nonuniformity << "\n";
          EXPECT_GT(estimate.error, 0.1 * error);
          EXPECT_LT(estimate.error, 10.0 * error);
          if (pass == 1) {
            EXPECT_LT(estimate.nonuniformity, 4.0);  // adapted once: measured 1.04 .. 3.4
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace swimcont

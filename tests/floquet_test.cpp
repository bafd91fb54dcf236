// Floquet multipliers (docs/theory.md sections 2-5): the monodromy from condensing the collocation
// Jacobian against the exact one (linear oscillator) and against the variational equations
// (Duffing), the half-period map against the full period, and the sorting of the multipliers.
#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/floquet.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <iostream>

namespace swimcont {
namespace {

std::unique_ptr<Model> load_model(const std::string& name) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open(name), {});
}

// The linear oscillator's homogeneous part z' = A z: monodromy exp(A t).
Eigen::MatrixXd linear_oscillator_flow(const Eigen::VectorXd& p, double t) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -p[2], -p[1];
  return (a * t).exp();
}

Eigen::VectorXd solved_orbit(const CollocationSystem& system, const Eigen::VectorXd& p) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(system.size());
  NewtonReport report = solve_collocation(system, p, u, {1e-12, 30});
  EXPECT_TRUE(report.converged);
  return u;
}

TEST(Floquet, LinearOscillatorMultipliersAreExpLambdaT) {
  auto model = load_model("linear_oscillator");
  for (double k : {2.0, 0.01}) {  // complex pair; two real multipliers (c^2 > 4k)
    Eigen::VectorXd p = model->default_parameters();
    p[2] = k;
    const double c = p[1], period = model->period(p);
    CollocationSystem system(*model, CollocationMesh(20, 4), OrbitSymmetry::none);
    const Eigen::VectorXd u = solved_orbit(system, p);
    const Eigen::MatrixXd monodromy = system.period_map_jacobian(u, p);
    EXPECT_LT((monodromy - linear_oscillator_flow(p, period)).norm(), 1e-9) << "k = " << k;
    // Roots of lambda^2 + c lambda + k: mu = exp(lambda T).
    const std::complex<double> root = std::sqrt(std::complex<double>(c * c - 4 * k, 0.0));
    std::vector<std::complex<double>> exact{std::exp((-c + root) / 2.0 * period), std::exp((-c - root) / 2.0 * period)};
    if (std::abs(exact[1]) > std::abs(exact[0]) || (std::abs(std::abs(exact[0]) - std::abs(exact[1])) < 1e-12 &&
                                                   exact[1].imag() > exact[0].imag()))
      std::swap(exact[0], exact[1]);
    FloquetMultipliers mu = floquet_multipliers(monodromy);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(std::abs(mu.values[i] - exact[i]), 1e-9 * std::max(1.0, std::abs(exact[i]))) << "k = " << k << " i " << i;
      // Eigenvectors: M v = mu v.
      EXPECT_LT((monodromy.cast<std::complex<double>>() * mu.vectors.col(i) - mu.values[i] * mu.vectors.col(i)).norm(),
                1e-12);
    }
    EXPECT_TRUE(mu.stable());
    EXPECT_NEAR(mu.largest_modulus(), std::abs(exact[0]), 1e-9);

    // The half-period map of the symmetric orbit: DP = S M_h, and eig(DP)^2 are the multipliers.
    CollocationSystem half(*model, CollocationMesh(10, 4, 0.5), OrbitSymmetry::half_period);
    const Eigen::VectorXd uh = solved_orbit(half, p);
    const Eigen::MatrixXd dp = half.period_map_jacobian(uh, p);
    EXPECT_LT((dp + linear_oscillator_flow(p, period / 2)).norm(), 1e-9);
    FloquetMultipliers from_half = floquet_multipliers_from_half_map(dp);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(std::abs(from_half.values[i] - mu.values[i]), 1e-9 * std::max(1.0, std::abs(mu.values[i])));
      EXPECT_LT(std::abs(from_half.map_eigenvalues[i] * from_half.map_eigenvalues[i] - from_half.values[i]), 1e-15);
    }
  }
}

// Duffing (nonlinear, so the monodromy depends on the orbit): condensation against the
// variational equations integrated from the orbit's z(0), for both formulations, on default
// parameters and on a large-amplitude orbit.
TEST(Floquet, CondensedMonodromyMatchesTheVariationalEquations) {
  auto model = load_model("duffing");
  Eigen::VectorXd large = model->default_parameters();
  large[model->parameter_index("b")] = 1.0;
  large[model->parameter_index("A")] = 5.0;
  const IntegratorOptions tight{1e-13, 1e-14, 1e-4};
  for (const Eigen::VectorXd& p : {model->default_parameters(), large}) {
    const double period = model->period(p);
    Flow settle = integrate_flow(*model, p, Eigen::VectorXd::Zero(2), 0.0, 60 * period, false);
    CollocationSystem full(*model, CollocationMesh(80, 5), OrbitSymmetry::none);
    Eigen::VectorXd u = full.discretise([&](double s) {
      return s == 0.0 ? settle.state : integrate_flow(*model, p, settle.state, 0.0, s * period, false, tight).state;
    });
    ASSERT_TRUE(solve_collocation(full, p, u, {1e-12, 30}).converged);
    const Eigen::MatrixXd monodromy = full.period_map_jacobian(u, p);
    const Flow flow = integrate_flow(*model, p, u.head(2), 0.0, period, true, tight);
    const double difference = (monodromy - flow.sensitivity).lpNorm<Eigen::Infinity>();
    std::cout << "Duffing A = " << p[4] << ": |M_collocation - M_variational| = " << difference
              << ", multipliers " << floquet_multipliers(monodromy).values.transpose() << "\n";
    EXPECT_LT(difference, 1e-9);

    CollocationSystem half(*model, CollocationMesh(40, 5, 0.5), OrbitSymmetry::half_period);
    Eigen::VectorXd uh = full.transfer(u, half);
    ASSERT_TRUE(solve_collocation(half, p, uh, {1e-12, 30}).converged);
    const Eigen::MatrixXd dp = half.period_map_jacobian(uh, p);
    const Flow half_flow = integrate_flow(*model, p, uh.head(2), 0.0, period / 2, true, tight);
    EXPECT_LT((dp + half_flow.sensitivity).lpNorm<Eigen::Infinity>(), 1e-9);  // S = -I
    // DP^2 is the full-period monodromy of the symmetric orbit, and the multipliers agree.
    // (At A = 5 the attracting orbit found above is asymmetric; the half-period problem
    // finds the coexisting symmetric one, so the reference is integrated from its own z(0).)
    const Flow symmetric_flow = integrate_flow(*model, p, uh.head(2), 0.0, period, true, tight);
    EXPECT_LT((symmetric_flow.state - uh.head(2)).norm(), 1e-9);
    EXPECT_LT((dp * dp - symmetric_flow.sensitivity).lpNorm<Eigen::Infinity>(), 1e-9);
    FloquetMultipliers mu_full = floquet_multipliers(symmetric_flow.sensitivity);
    FloquetMultipliers mu_half = floquet_multipliers_from_half_map(dp);
    std::cout << "  symmetric orbit: multipliers " << mu_half.values.transpose() << ", eig(DP) "
              << mu_half.map_eigenvalues.transpose() << "\n";
    for (int i = 0; i < 2; ++i)
      EXPECT_LT(std::abs(mu_full.values[i] - mu_half.values[i]), 1e-9 * std::max(1.0, std::abs(mu_full.values[i])));
  }
}

// The monodromy from an assembled Jacobian (no model evaluations) equals the one from (u, p).
TEST(Floquet, MonodromyFromTheAssembledJacobianMatches) {
  auto model = load_model("duffing");
  Eigen::VectorXd p = model->default_parameters();
  for (OrbitSymmetry symmetry : {OrbitSymmetry::none, OrbitSymmetry::half_period}) {
    const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
    for (int ntst : {2, 7}) {
      CollocationSystem system(*model, CollocationMesh(ntst, 3, span), symmetry);
      Eigen::VectorXd u = system.discretise([](double s) { return Eigen::Vector2d(std::cos(6.3 * s), 0.4 - s); });
      const Eigen::MatrixXd expected = system.period_map_jacobian(u, p);
      Eigen::SparseMatrix<double> jacobian, bordered;
      Eigen::VectorXd residual, border = Eigen::VectorXd::Ones(system.size() + 1);
      system.linearise(u, p, -1, nullptr, jacobian, residual);
      system.linearise(u, p, 0, &border, bordered, residual);
      EXPECT_LT((system.period_map_jacobian(jacobian) - expected).norm(), 1e-13 * expected.norm());
      EXPECT_LT((system.period_map_jacobian(bordered) - expected).norm(), 1e-13 * expected.norm());
    }
    CollocationSystem single(*model, CollocationMesh(1, 3, span), symmetry);
    Eigen::SparseMatrix<double> jacobian;
    Eigen::VectorXd residual, u = Eigen::VectorXd::Zero(single.size());
    single.linearise(u, p, -1, nullptr, jacobian, residual);
    EXPECT_THROW(single.period_map_jacobian(jacobian), Error);
  }
}

TEST(Floquet, SortedByDecreasingModulusWithHalfMapSigns) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(4, 4);
  m(0, 0) = 0.5;
  m(1, 1) = -1.0;                       // a half-map eigenvalue -1: multiplier +1 (pitchfork)
  m(2, 2) = 0.2;
  m(2, 3) = -1.5;
  m(3, 2) = 1.5;
  m(3, 3) = 0.2;  // a complex pair 0.2 +- 1.5 i, modulus 1.513
  FloquetMultipliers full = floquet_multipliers(m);
  ASSERT_EQ(full.values.size(), 4);
  EXPECT_NEAR(std::abs(full.values[0]), std::hypot(0.2, 1.5), 1e-14);
  EXPECT_GT(full.values[0].imag(), 0.0);  // the pair: positive imaginary part first
  EXPECT_NEAR(full.values[1].imag(), -1.5, 1e-14);
  EXPECT_NEAR(full.values[2].real(), -1.0, 1e-14);
  EXPECT_NEAR(full.values[3].real(), 0.5, 1e-14);
  EXPECT_FALSE(full.stable());
  FloquetMultipliers half = floquet_multipliers_from_half_map(m);
  EXPECT_NEAR(half.values[2].real(), 1.0, 1e-14);
  EXPECT_NEAR(half.map_eigenvalues[2].real(), -1.0, 1e-14);
  EXPECT_NEAR(half.values[3].real(), 0.25, 1e-14);
  // On the unit circle is not unstable; beyond the tolerance is.
  Eigen::MatrixXd on_circle = Eigen::MatrixXd::Identity(2, 2);
  on_circle(0, 0) = -1.0;
  EXPECT_TRUE(floquet_multipliers(on_circle).stable());
  on_circle(0, 0) = -1.0 - 1e-6;
  EXPECT_FALSE(floquet_multipliers(on_circle).stable());
}

}  // namespace
}  // namespace swimcont

// Shooting (Newton on the period map with the variational equations): the independent check
// of the collocation orbits. Against the linear oscillator's exact orbit and monodromy, and
// half- against full-period maps on Duffing.
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <complex>

namespace swimcont {
namespace {

std::unique_ptr<Model> load_model(const std::string& name) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open(name), {});
}

TEST(Shooting, LinearOscillatorOrbitAndMonodromyAreExact) {
  auto model = load_model("linear_oscillator");
  const Eigen::VectorXd p = model->default_parameters();
  const double omega = p[0], c = p[1], k = p[2], A = p[3], period = model->period(p);
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> x0 = A / (k - omega * omega + i * c * omega);
  Eigen::Vector2d exact(x0.real(), (i * omega * x0).real());
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -k, -c;
  for (OrbitSymmetry symmetry : {OrbitSymmetry::none, OrbitSymmetry::half_period}) {
    ShootingResult result = shoot_periodic_orbit(*model, p, Eigen::Vector2d(3.0, -2.0), symmetry);
    ASSERT_TRUE(result.converged);
    EXPECT_LE(result.iterations, 3);  // linear: one Newton step, then a check
    EXPECT_LT((result.initial_state - exact).norm(), 1e-10);
    const Eigen::MatrixXd expected =
        symmetry == OrbitSymmetry::none ? Eigen::MatrixXd((a * period).exp()) : Eigen::MatrixXd(-(a * (period / 2)).exp());
    EXPECT_LT((result.map_jacobian - expected).norm(), 1e-10);
  }
}

TEST(Shooting, DuffingHalfMapSquaredIsTheMonodromy) {
  auto model = load_model("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  ShootingResult full = shoot_periodic_orbit(*model, p, Eigen::Vector2d(0.5, 0.0), OrbitSymmetry::none);
  ShootingResult half = shoot_periodic_orbit(*model, p, Eigen::Vector2d(0.5, 0.0), OrbitSymmetry::half_period);
  ASSERT_TRUE(full.converged);
  ASSERT_TRUE(half.converged);
  EXPECT_LT((full.initial_state - half.initial_state).norm(), 1e-10);
  EXPECT_LT((half.map_jacobian * half.map_jacobian - full.map_jacobian).norm(), 1e-9);
  // The fixed point: P(z0) = z0 to the tolerance.
  Flow flow = integrate_flow(*model, p, full.initial_state, 0.0, model->period(p), false, {1e-12, 1e-13, 1e-4});
  EXPECT_LT((flow.state - full.initial_state).norm(), 1e-10);
}

TEST(Shooting, ReportsNonConvergence) {
  auto model = load_model("duffing");
  ShootingOptions options;
  options.max_iterations = 1;
  ShootingResult result =
      shoot_periodic_orbit(*model, model->default_parameters(), Eigen::Vector2d(5.0, 5.0), OrbitSymmetry::none, options);
  EXPECT_FALSE(result.converged);
  EXPECT_THROW(shoot_periodic_orbit(*model, model->default_parameters(), Eigen::VectorXd::Zero(3), OrbitSymmetry::none),
               Error);
}

}  // namespace
}  // namespace swimcont

// The plugin loader and the Model wrapper, on the small test models.
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swimcont {
namespace {

PluginLoader build_tree_loader() { return PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}); }

TEST(PluginLoader, LoadsDuffingAndEvaluates) {
  auto lib = build_tree_loader().open("duffing");
  auto model = PluginLoader::instantiate(lib, {});
  EXPECT_EQ(model->name(), "duffing");
  EXPECT_EQ(model->state_dimension(), 2);
  EXPECT_EQ(model->frequency_parameter(), model->parameter_index("omega"));
  ASSERT_TRUE(model->symmetry_sign().has_value());
  Eigen::VectorXd p = model->default_parameters();
  Eigen::VectorXd z(2);
  z << 0.3, -0.2;
  const double t = 0.7;
  Eigen::VectorXd f = model->rhs(t, z, p);
  EXPECT_NEAR(f[1], p[4] * std::cos(p[0] * t) - p[1] * z[1] - p[2] * z[0] - p[3] * std::pow(z[0], 3), 1e-15);
  // Automatic-differentiation Jacobians against central differences.
  Eigen::MatrixXd J = model->jacobian_state(t, z, p);
  Eigen::MatrixXd Jp = model->jacobian_parameters(t, z, p);
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(2);
    dz[k] = h;
    Eigen::VectorXd fd = (model->rhs(t, z + dz, p) - model->rhs(t, z - dz, p)) / (2 * h);
    EXPECT_LT((fd - J.col(k)).norm(), 1e-8);
  }
  for (int k = 0; k < model->parameter_count(); ++k) {
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(p.size());
    dp[k] = h;
    Eigen::VectorXd fd = (model->rhs(t, z, p + dp) - model->rhs(t, z, p - dp)) / (2 * h);
    EXPECT_LT((fd - Jp.col(k)).norm(), 1e-8);
  }
  Eigen::VectorXd ft(2);
  model->jacobian_time(t, z.data(), p.data(), ft.data());
  Eigen::VectorXd fd = (model->rhs(t + h, z, p) - model->rhs(t - h, z, p)) / (2 * h);
  EXPECT_LT((fd - ft).norm(), 1e-8);
}

TEST(PluginLoader, MissingPluginSaysWhereItLooked) {
  try {
    build_tree_loader().find("no_such_model");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_model"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(SWIMCONT_BUILD_PLUGIN_DIR), std::string::npos);
  }
}

TEST(PluginLoader, RejectsPathsAsNames) {
  EXPECT_THROW(build_tree_loader().find("../etc/evil"), PluginError);
}

TEST(PluginLoader, NonPluginLibraryIsRejected) {
  // libm is a shared library but not a swimcont plugin.
  try {
    PluginLoader::open_file("/lib/x86_64-linux-gnu/libm.so.6");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("not a swimcont plugin"), std::string::npos);
  }
}

TEST(Model, NonFiniteOutputIsAnErrorNamingTheState) {
  auto model = PluginLoader::instantiate(build_tree_loader().open("duffing"), {});
  Eigen::VectorXd p = model->default_parameters();
  Eigen::VectorXd z(2);
  z << std::nan(""), 0.0;
  try {
    model->rhs(0.0, z, p);
    FAIL();
  } catch (const ModelEvaluationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rhs"), std::string::npos);
    EXPECT_NE(what.find("x = nan"), std::string::npos);
    EXPECT_NE(what.find("omega = 1"), std::string::npos);
  }
}

}  // namespace
}  // namespace swimcont

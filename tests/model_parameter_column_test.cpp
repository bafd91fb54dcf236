// The single-parameter evaluation (ABI entry evaluate_parameter, Model::evaluate with a
// parameter index) that collocation uses in continuation: every output equals the separate
// evaluations (rhs, jacobian_state, the column of jacobian_parameters, jacobian_time), for the
// swimmer's analytic code (fixed-size N = 3 and dynamic-size N = 5) and for a model whose
// derivatives come from the SDK's automatic differentiation (Duffing).
#include "core/errors.hpp"
#include "core/model.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swimcont {
namespace {

// The same arithmetic by two routes: equal to round-off, relative to the entry's size.
constexpr double kTolerance = 1e-13;

void expect_close(const double* a, const double* b, int count, const std::string& what) {
  for (int i = 0; i < count; ++i)
    EXPECT_NEAR(a[i], b[i], kTolerance * std::max(1.0, std::abs(b[i]))) << what << " entry " << i;
}

void check_every_parameter(const Model& model, const Eigen::VectorXd& z, const Eigen::VectorXd& p, double t) {
  const int n = model.state_dimension();
  const Eigen::VectorXd f = model.rhs(t, z, p);
  const Eigen::MatrixXd fz = model.jacobian_state(t, z, p);
  const Eigen::MatrixXd fp = model.jacobian_parameters(t, z, p);
  Eigen::VectorXd ft(n);
  model.jacobian_time(t, z.data(), p.data(), ft.data());
  for (int k = 0; k < model.parameter_count(); ++k) {
    Eigen::VectorXd f1(n), column(n), ft1(n);
    Eigen::MatrixXd fz1(n, n);
    model.evaluate(t, z.data(), p.data(), f1.data(), fz1.data(), k, column.data(), ft1.data());
    const std::string what = model.name() + ", parameter " + model.parameters()[k].name;
    expect_close(f1.data(), f.data(), n, what + ": f");
    expect_close(fz1.data(), fz.data(), n * n, what + ": df/dz");
    expect_close(column.data(), fp.col(k).data(), n, what + ": df/dp column");
    expect_close(ft1.data(), ft.data(), n, what + ": df/dt");
    // Only the column asked for.
    Eigen::VectorXd alone(n);
    model.evaluate(t, z.data(), p.data(), nullptr, nullptr, k, alone.data(), nullptr);
    expect_close(alone.data(), fp.col(k).data(), n, what + ": df/dp column alone");
  }
  Eigen::VectorXd column(n);
  EXPECT_THROW(model.evaluate(t, z.data(), p.data(), nullptr, nullptr, model.parameter_count(), column.data(), nullptr),
               Error);
}

std::unique_ptr<Model> load(const std::string& name, std::vector<std::pair<std::string, int64_t>> options = {}) {
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open(name), options);
}

TEST(ModelParameterColumn, SwimmerAnalyticColumnsEqualTheFullJacobian) {
  for (int links : {3, 5}) {
    auto model = load("nlink", {{"links", links}});
    Eigen::VectorXd p = model->default_parameters();
    for (int k = 0; k < p.size(); ++k) p[k] += 0.1 * std::sin(1.0 + k);  // every parameter matters
    p[model->parameter_index("omega")] = 1.7;
    Eigen::VectorXd z(model->state_dimension());
    for (int i = 0; i < z.size(); ++i) z[i] = 0.4 * std::cos(2.0 + i);
    check_every_parameter(*model, z, p, 0.37);
  }
}

TEST(ModelParameterColumn, AutomaticDifferentiationColumnsEqualTheFullJacobian) {
  auto model = load("duffing");
  check_every_parameter(*model, Eigen::Vector2d(0.3, -0.8), model->default_parameters(), 1.1);
}

}  // namespace
}  // namespace swimcont

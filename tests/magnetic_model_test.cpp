// The magnetic swimmer (models/magnetic, docs/model.md "The magnetic swimmer"): its resistance
// matrix is the N-link swimmer's with the head as reference link (an independent implementation
// of the same resistive-force theory, nlink_swimmer.hpp), its right-hand side has the declared
// Z2 symmetry, and the plugin declares theta_1 as orientation and angle state with its body.
#include "models/magnetic/magnetic_swimmer.hpp"
#include "models/nlink/nlink_swimmer.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swimcont {
namespace {

TEST(MagneticSwimmer, ResistanceMatrixIsTheNLinkSwimmersWithTheHeadAsReference) {
  for (int links : {2, 3, 5}) {
    const nlink::NLinkSwimmer<Eigen::Dynamic> swimmer(links, 1);
    std::vector<double> phi(links - 1);
    for (int j = 0; j < links - 1; ++j) phi[j] = 0.7 * std::sin(1.3 * j + 0.4) - 0.2;
    const Eigen::MatrixXd expected = swimmer.resistance(phi.data(), magnetic::kNormalDrag);
    std::vector<double> R;
    magnetic::resistance(links, phi.data(), R);
    const int m = links + 2;
    ASSERT_EQ(expected.rows(), m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) EXPECT_NEAR(R[a * m + b], expected(a, b), 1e-13) << links << " links, " << a << ", " << b;
  }
}

TEST(MagneticSwimmer, PluginDeclaresItsOrientationAngleStateBodyAndSymmetry) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  const auto model = PluginLoader::instantiate(loader.open("magnetic"), {{"links", 3}});
  EXPECT_EQ(model->state_names(), (std::vector<std::string>{"theta_1", "phi_1", "phi_2"}));
  EXPECT_EQ(model->orientation_state(), 0);
  ASSERT_EQ(model->angle_states().size(), 1u);
  EXPECT_EQ(model->angle_states()[0].state, 0);
  EXPECT_EQ(model->angle_states()[0].period, 2.0 * std::numbers::pi);
  ASSERT_TRUE(model->body().has_value());
  EXPECT_EQ(model->body()->links.size(), 3u);
  EXPECT_EQ(model->body()->links[2].terms, (std::vector<std::pair<int, double>>{{1, 1.0}, {2, 1.0}}));
  // f(S z, t + T/2) = S f(z, t) with S = -I, and the head torque m_B0 sin(b sin(omega t) - theta_1)
  // turns a straight swimmer at rest as the free body it is: theta_1' = M / R_theta (the
  // straight chain's rotational resistance about the head centre).
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("omega")] = 1.7;
  p[model->parameter_index("b")] = 0.9;
  const Eigen::Vector3d z(0.3, -0.5, 0.8);
  const double t = 0.6, T = model->period(p);
  const Eigen::VectorXd f = model->rhs(t, z, p), mirrored = model->rhs(t + 0.5 * T, -z, p);
  EXPECT_LT((mirrored + f).norm(), 1e-13 * (1.0 + f.norm()));
  std::vector<double> R;
  const double straight[2] = {0.0, 0.0};
  magnetic::resistance(3, straight, R);
  const Eigen::MatrixXd Rm = Eigen::Map<const Eigen::Matrix<double, 5, 5, Eigen::RowMajor>>(R.data());
  const double M = std::sin(0.9 * std::sin(1.7 * t) - 0.3);
  const Eigen::VectorXd xi = Rm.ldlt().solve((Eigen::VectorXd(5) << 0, 0, M, 0, 0).finished());
  EXPECT_NEAR(model->rhs(t, Eigen::Vector3d(0.3, 0.0, 0.0), p)[0], xi[2], 1e-14);
}

}  // namespace
}  // namespace swimcont

// The magnetic swimmer (models/magnetic, docs/model.md "The magnetic swimmer"): its resistance
// matrix is the N-link swimmer's with the head as reference link (an independent implementation
// of the same resistive-force theory, nlink_swimmer.hpp), its right-hand side has the declared
// Z2 symmetry, the plugin declares theta_1 as orientation and angle state with its body, and the
// SDK's automatic derivatives of it (fixed-size at three links, run-time sized at four) equal the
// hand-written ones of bench/magnetic_jacobian.hpp, which equal central differences.
#include "bench/magnetic_jacobian.hpp"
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

// The plugin's f, df/dz, df/dp, df/dt (the full request, the continuation request with one column,
// and df/dz alone: each a different number of derivative directions) against the hand-written
// evaluation, and the hand-written one against central differences of f.
template <int N>
void expect_sdk_derivatives_are_the_hand_written_ones() {
  SCOPED_TRACE(std::to_string(N) + " links");
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  const auto model = PluginLoader::instantiate(loader.open("magnetic"), {{"links", N}});
  const magnetic::HandWrittenJacobian<N> reference;
  constexpr int np = magnetic::HandWrittenJacobian<N>::kParameters;
  ASSERT_EQ(model->parameter_count(), np);
  ASSERT_EQ(model->parameter_index("omega"), reference.kOmega);
  ASSERT_EQ(model->parameter_index("m_B0"), reference.kMB0);
  ASSERT_EQ(model->parameter_index("b"), reference.kB);
  ASSERT_EQ(model->parameter_index("k_1"), reference.kFirstStiffness);
  Eigen::VectorXd p(np);
  for (int i = 0; i < np; ++i) p[i] = 0.8 + 0.3 * std::sin(2.1 * i + 0.5);
  Eigen::VectorXd z(N);
  for (int i = 0; i < N; ++i) z[i] = 0.9 * std::sin(1.7 * i + 0.3);
  const double t = 0.7;
  Eigen::VectorXd f(N), fr(N), dfdt(N), dfdtr(N), column(N);
  Eigen::MatrixXd dfdz(N, N), dfdzr(N, N), dfdp(N, np), dfdpr(N, np), alone(N, N);
  model->evaluate(t, z.data(), p.data(), f.data(), dfdz.data(), dfdp.data(), dfdt.data());
  reference.evaluate(t, z.data(), p.data(), fr.data(), dfdzr.data(), dfdpr.data(), dfdtr.data());
  constexpr double kSame = 1e-12;
  EXPECT_LT((f - fr).norm(), kSame * fr.norm());
  EXPECT_LT((dfdz - dfdzr).norm(), kSame * dfdzr.norm()) << dfdz << "\n\n" << dfdzr;
  EXPECT_LT((dfdp - dfdpr).norm(), kSame * dfdpr.norm()) << dfdp << "\n\n" << dfdpr;
  EXPECT_LT((dfdt - dfdtr).norm(), kSame * dfdtr.norm());
  model->evaluate(t, z.data(), p.data(), f.data(), dfdz.data(), reference.kB, column.data(), dfdt.data());
  EXPECT_LT((dfdz - dfdzr).norm(), kSame * dfdzr.norm());
  EXPECT_LT((column - dfdpr.col(reference.kB)).norm(), kSame * dfdpr.norm());
  EXPECT_LT((dfdt - dfdtr).norm(), kSame * dfdtr.norm());
  Eigen::VectorXd reference_column(N);
  reference.evaluate(t, z.data(), p.data(), nullptr, nullptr, reference.kB, reference_column.data(), nullptr);
  EXPECT_EQ(reference_column, dfdpr.col(reference.kB));
  model->jacobian_state(t, z.data(), p.data(), alone.data());
  EXPECT_LT((alone - dfdzr).norm(), kSame * dfdzr.norm());
  // Central differences of the hand-written f: truncation h^2 ~ 1e-10, rounding 1e-16 / h.
  constexpr double h = 1e-5, kDifference = 1e-8;
  auto rhs = [&](double s, const Eigen::VectorXd& zz, const Eigen::VectorXd& pp) {
    Eigen::VectorXd out(N);
    reference.evaluate(s, zz.data(), pp.data(), out.data(), nullptr, nullptr, nullptr);
    return out;
  };
  for (int j = 0; j < N; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(N, j) * h;
    EXPECT_LT(((rhs(t, z + e, p) - rhs(t, z - e, p)) / (2 * h) - dfdzr.col(j)).norm(), kDifference) << "z " << j;
  }
  for (int j = 0; j < np; ++j) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(np, j) * h;
    EXPECT_LT(((rhs(t, z, p + e) - rhs(t, z, p - e)) / (2 * h) - dfdpr.col(j)).norm(), kDifference) << "p " << j;
  }
  EXPECT_LT(((rhs(t + h, z, p) - rhs(t - h, z, p)) / (2 * h) - dfdtr).norm(), kDifference);
}

TEST(MagneticSwimmer, SdkDerivativesEqualTheHandWrittenOnesAndCentralDifferences) {
  expect_sdk_derivatives_are_the_hand_written_ones<3>();  // fixed-size derivatives
  expect_sdk_derivatives_are_the_hand_written_ones<4>();  // bounded (run-time sized) ones
  expect_sdk_derivatives_are_the_hand_written_ones<2>();
}

}  // namespace
}  // namespace swimcont

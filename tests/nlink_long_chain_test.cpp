// The recursive formulation of the N-link swimmer (models/nlink/nlink_swimmer.hpp, docs/model.md
// "Long chains: the recursive formulation") against three independent references, for
// N = 3..128 links (the plugin's bound) and reference links at the head, the middle and the tail:
//  - the resistance problem assembled densely and solved in long double (nlink_reference.hpp),
//    a truth about 1000x more accurate than double at these condition numbers;
//  - complex-step derivatives of that long-double solve (exact to rounding: no difference
//    quotient) for df/dphi;
//  - the dense double formulation (nlink_dense.hpp, the plugin's for N <= 3), which
//    carries an error of about cond(R) x 1e-16 of its own;
//  - central differences of the recursive rhs itself for df/dphi, df/dp and df/dt.
#include "models/nlink/nlink_dense.hpp"
#include "models/nlink/nlink_reference.hpp"
#include "models/nlink/nlink_swimmer.hpp"

#include "nlink_test_points.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace swimcont {
namespace {

namespace ref = nlink::reference;

using Point = swimcont_test::NLinkPoint;

// The test's random points (tests/nlink_test_points.hpp).
Point random_point(int links, std::mt19937& rng) {
  constexpr swimcont_test::PointSpread kLongChainSpread{1.7, 0.5, 0.5, 0.4, 1.5};
  return swimcont_test::random_point(links, rng, kLongChainSpread);
}

double relative_error(const Eigen::MatrixXd& value, const Eigen::MatrixXd& truth) {
  return (value - truth).cwiseAbs().maxCoeff() / truth.cwiseAbs().maxCoeff();
}

// The chains of the checks: N links with the reference link at the head, in the middle, at the tail.
struct Chain {
  int links, body_link;
  std::string name() const { return std::to_string(links) + " links, body link " + std::to_string(body_link); }
};
std::vector<Chain> chains() {
  std::vector<Chain> out;
  for (int links : {3, 4, 6, 12, 24, 48, 96, 128})  // 128: the plugin's bound on links
    for (int body_link : {1, (links + 1) / 2, links}) out.push_back({links, body_link});
  return out;
}

Eigen::VectorXd long_double_rhs(int links, int r, const Point& x) {
  const int J = links - 1;
  const std::vector<long double> phi(x.z.data(), x.z.data() + J);
  const auto xi = ref::body_velocity<long double>(links, r, phi, ref::torques<long double>(J, x.t, phi, x.p.data()),
                                                  x.p[nlink::ParameterLayout::drag_ratio]);
  Eigen::VectorXd f(J);
  for (int j = 0; j < J; ++j) f[j] = static_cast<double>(xi[3 + j]);
  return f;
}

// Column k of df/dphi by a complex step of 1e-40 through the long-double solve.
Eigen::VectorXd complex_step_column(int links, int r, const Point& x, int k) {
  using C = std::complex<long double>;
  const int J = links - 1;
  const long double h = 1e-40L;
  std::vector<C> phi(J);
  for (int j = 0; j < J; ++j) phi[j] = C(x.z[j], j == k ? h : 0.0L);
  const auto xi = ref::body_velocity<C>(links, r, phi, ref::torques<C>(J, x.t, phi, x.p.data()),
                                        C(x.p[nlink::ParameterLayout::drag_ratio]));
  Eigen::VectorXd column(J);
  for (int j = 0; j < J; ++j) column[j] = static_cast<double>(xi[3 + j].imag() / h);
  return column;
}

struct Outputs {
  Eigen::VectorXd f, dfdt;
  Eigen::MatrixXd dfdz, dfdp;
};
template <class Swimmer>
Outputs evaluate_all(const Swimmer& s, const Point& x) {
  const int J = s.joints();
  Outputs o{Eigen::VectorXd(J), Eigen::VectorXd(J), Eigen::MatrixXd(J, J), Eigen::MatrixXd(J, s.layout().count())};
  s.evaluate(x.t, x.z.data(), x.p.data(), o.f.data(), o.dfdz.data(), -1, o.dfdp.data(), o.dfdt.data());
  return o;
}

TEST(NLinkLongChain, RightHandSideMatchesTheLongDoubleReference) {
  std::mt19937 rng(21);
  for (const Chain& c : chains()) {
    SCOPED_TRACE(c.name());
    const nlink::NLinkSwimmer<> swimmer(c.links, c.body_link);
    for (int trial = 0; trial < 3; ++trial) {
      const Point x = random_point(c.links, rng);
      Eigen::VectorXd f(c.links - 1);
      swimmer.rhs(x.t, x.z.data(), x.p.data(), f.data());
      EXPECT_LE(relative_error(f, long_double_rhs(c.links, c.body_link - 1, x)), 2e-12);
    }
  }
}

// All columns up to 24 links; beyond, the first and last joint, the two next to the reference
// link and one in between on each side (the cases of eq. L8), to keep the O(N^4) reference short.
TEST(NLinkLongChain, StateJacobianMatchesComplexStepDerivatives) {
  std::mt19937 rng(22);
  for (const Chain& c : chains()) {
    SCOPED_TRACE(c.name());
    const int J = c.links - 1, r = c.body_link - 1;
    const nlink::NLinkSwimmer<> swimmer(c.links, c.body_link);
    const Point x = random_point(c.links, rng);
    Eigen::MatrixXd dfdz(J, J);
    swimmer.jacobian_state(x.t, x.z.data(), x.p.data(), dfdz.data());
    std::vector<int> columns;
    if (c.links <= 24) {
      for (int k = 0; k < J; ++k) columns.push_back(k);
    } else {
      for (int k : {0, r / 2, r - 1, r, (r + J) / 2, J - 1})
        if (k >= 0 && k < J && std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    }
    const double scale = dfdz.cwiseAbs().maxCoeff();
    for (int k : columns) {
      const Eigen::VectorXd truth = complex_step_column(c.links, r, x, k);
      EXPECT_LE((dfdz.col(k) - truth).cwiseAbs().maxCoeff(), 5e-12 * scale) << "column " << k;
    }
  }
}

// Against the dense double formulation: to within its own error, 10 eps cond(R) (it factorises R;
// the recursive sweeps do not), and at least 1e-13.
TEST(NLinkLongChain, AgreesWithTheDenseFormulation) {
  std::mt19937 rng(23);
  for (const Chain& c : chains()) {
    SCOPED_TRACE(c.name());
    const nlink::NLinkSwimmer<> swimmer(c.links, c.body_link);
    const nlink::DenseNLinkSwimmer<> dense(c.links, c.body_link);
    const Point x = random_point(c.links, rng);
    const Eigen::MatrixXd R = dense.resistance(x.z.data(), x.p[nlink::ParameterLayout::drag_ratio]);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(R).singularValues();
    const double tolerance = std::max(1e-13, 10 * std::numeric_limits<double>::epsilon() * sv[0] / sv[sv.size() - 1]);
    EXPECT_LE(relative_error(swimmer.resistance(x.z.data(), x.p[1]), R), 1e-14);  // eq. L3, entry by entry
    const Outputs a = evaluate_all(swimmer, x), b = evaluate_all(dense, x);
    EXPECT_LE(relative_error(a.f, b.f), tolerance);
    EXPECT_LE(relative_error(a.dfdz, b.dfdz), tolerance);
    EXPECT_LE(relative_error(a.dfdp, b.dfdp), tolerance);
    EXPECT_LE(relative_error(a.dfdt, b.dfdt), tolerance);
    // One column of df/dp at a time (continuation's request) is that column of the whole.
    for (int k = 0; k < swimmer.layout().count(); ++k) {
      Eigen::VectorXd f(c.links - 1), column(c.links - 1);
      swimmer.evaluate(x.t, x.z.data(), x.p.data(), f.data(), nullptr, k, column.data(), nullptr);
      EXPECT_LE((column - a.dfdp.col(k)).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, a.dfdp.cwiseAbs().maxCoeff()))
          << "parameter " << k;
    }
  }
}

// df/dphi, df/dp and df/dt against central differences (h = 1e-5) of the recursive rhs:
// |J - J_fd|_max <= 1e-6 max(1, |J|_max), as the plugin's test at small N. The rhs is accurate
// to ~1e-12 here (first test), so differences work at 96 links too.
TEST(NLinkLongChain, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(24);
  for (const Chain& c : chains()) {
    if (c.links < 12) continue;  // nlink_model_test covers N = 2, 3, 6 through the plugin
    SCOPED_TRACE(c.name());
    const nlink::NLinkSwimmer<> swimmer(c.links, c.body_link);
    const int J = c.links - 1, np = swimmer.layout().count();
    const Point x = random_point(c.links, rng);
    const Outputs o = evaluate_all(swimmer, x);
    const double h = 1e-5;
    auto rhs = [&](double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) {
      Eigen::VectorXd f(J);
      swimmer.rhs(t, z.data(), p.data(), f.data());
      return f;
    };
    Eigen::MatrixXd fdz(J, J), fdp(J, np);
    for (int k = 0; k < J; ++k) {
      Eigen::VectorXd dz = Eigen::VectorXd::Zero(J);
      dz[k] = h;
      fdz.col(k) = (rhs(x.t, x.z + dz, x.p) - rhs(x.t, x.z - dz, x.p)) / (2 * h);
    }
    for (int k = 0; k < np; ++k) {
      Eigen::VectorXd dp = Eigen::VectorXd::Zero(np);
      dp[k] = h;
      fdp.col(k) = (rhs(x.t, x.z, x.p + dp) - rhs(x.t, x.z, x.p - dp)) / (2 * h);
    }
    const Eigen::VectorXd fdt = (rhs(x.t + h, x.z, x.p) - rhs(x.t - h, x.z, x.p)) / (2 * h);
    EXPECT_LE((o.dfdz - fdz).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, o.dfdz.cwiseAbs().maxCoeff()));
    EXPECT_LE((o.dfdp - fdp).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, o.dfdp.cwiseAbs().maxCoeff()));
    EXPECT_LE((o.dfdt - fdt).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, o.dfdt.cwiseAbs().maxCoeff()));
  }
}

// The fixed-size instances the plugin uses for 2, 3 and 6 links give the dynamic one's numbers.
template <int Links>
void expect_fixed_equals_dynamic(std::mt19937& rng) {
  for (int body_link = 1; body_link <= Links; ++body_link) {
    const nlink::NLinkSwimmer<Links> fixed(Links, body_link);
    const nlink::NLinkSwimmer<> dynamic(Links, body_link);
    const Point x = random_point(Links, rng);
    const Outputs a = evaluate_all(fixed, x), b = evaluate_all(dynamic, x);
    EXPECT_LE(relative_error(a.f, b.f), 1e-15);
    EXPECT_LE(relative_error(a.dfdz, b.dfdz), 1e-15);
    EXPECT_LE(relative_error(a.dfdp, b.dfdp), 1e-15);
    EXPECT_LE(relative_error(a.dfdt, b.dfdt), 1e-15);
  }
}
TEST(NLinkLongChain, FixedSizeInstancesGiveTheDynamicNumbers) {
  std::mt19937 rng(25);
  expect_fixed_equals_dynamic<2>(rng);
  expect_fixed_equals_dynamic<3>(rng);
  expect_fixed_equals_dynamic<6>(rng);
}

// A shape whose resistance matrix is not positive definite (drag_ratio < 0) throws and leaves
// no stale cache behind (nlink_chain.hpp, shape_cached): the next evaluation at the shape before
// it gives that shape's numbers again.
template <class Swimmer>
void expect_no_stale_cache_after_a_throw(std::mt19937& rng) {
  const Swimmer swimmer(4, 2);
  const Point x = random_point(4, rng), y = random_point(4, rng);
  Eigen::VectorXd before(3), after(3), unused(3);
  swimmer.rhs(x.t, x.z.data(), x.p.data(), before.data());
  Eigen::VectorXd indefinite = y.p;
  indefinite[nlink::ParameterLayout::drag_ratio] = -10.0;
  EXPECT_THROW(swimmer.rhs(y.t, y.z.data(), indefinite.data(), unused.data()), std::runtime_error);
  swimmer.rhs(x.t, x.z.data(), x.p.data(), after.data());
  EXPECT_EQ(after, before);
}
TEST(NLinkLongChain, AFailedShapeLeavesNoStaleCache) {
  std::mt19937 rng(26);
  expect_no_stale_cache_after_a_throw<nlink::NLinkSwimmer<>>(rng);
  expect_no_stale_cache_after_a_throw<nlink::DenseNLinkSwimmer<>>(rng);
}

}  // namespace
}  // namespace swimcont

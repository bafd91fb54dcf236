// The small-chain kernels of the dense N-link formulation (models/nlink/nlink_dense.hpp for a
// compile-time N, the plugin's N = 2, 3 and 6; docs/benchmarks.md, "The N-link model's evaluation
// for small chains"):
//  - SmallCholesky (nlink_small_cholesky.hpp) against Eigen's LLT on random SPD matrices, its
//    solves with leading zeros skipped, and its refusal of indefinite and NaN matrices;
//  - DenseNLinkSwimmer<2>, <3>, <6> against the run-time sized DenseNLinkSwimmer<> (Eigen's
//    products, blocked LLT and direct solve: an independent code path) at random points for
//    every reference link, every output and request, to 1e-13 relative (1e-12 for 6 links);
//  - the rhs against the long-double reference solve (nlink_reference.hpp);
//  - the per-shape cache: parameters changed between calls, and a failed shape.
#include "models/nlink/nlink_dense.hpp"
#include "models/nlink/nlink_reference.hpp"
#include "models/nlink/nlink_small_cholesky.hpp"

#include "nlink_test_points.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace swimcont {
namespace {

double relative_error(const Eigen::MatrixXd& value, const Eigen::MatrixXd& truth) {
  return (value - truth).cwiseAbs().maxCoeff() / truth.cwiseAbs().maxCoeff();
}

// A random SPD matrix with condition number about 10^decades.
template <int n>
Eigen::Matrix<double, n, n> random_spd(std::mt19937& rng, double decades) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, n, n> a;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = unit(rng);
  const Eigen::Matrix<double, n, n> q = Eigen::HouseholderQR<Eigen::Matrix<double, n, n>>(a).householderQ();
  Eigen::Matrix<double, n, 1> eigenvalues;
  for (int i = 0; i < n; ++i) eigenvalues[i] = std::pow(10.0, decades * (0.5 + 0.5 * unit(rng)));
  return q * eigenvalues.asDiagonal() * q.transpose();
}

template <int n>
void expect_cholesky_matches_eigen(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("n = " + std::to_string(n) + ", trial " + std::to_string(trial));
    const Eigen::Matrix<double, n, n> a = random_spd<n>(rng, 4.0);
    nlink::SmallCholesky<n> small;
    ASSERT_TRUE(small.compute(a));
    const Eigen::LLT<Eigen::Matrix<double, n, n>> llt(a);
    const Eigen::Matrix<double, n, n> eigen_l = llt.matrixL();
    Eigen::Matrix<double, n, n> l;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) l(i, j) = small.lower(i, j);
    // cond(A) ~ 1e4: the factors agree to about eps sqrt(cond) (relative to L's largest entry).
    EXPECT_LE(relative_error(l, eigen_l), 1e-13);
    EXPECT_LE(relative_error(l * l.transpose(), a), 1e-14);
    // Solves, with the leading rows of b zero and skipped (R xi = (0, tau), the columns of X).
    for (int first = 0; first < n; ++first) {
      Eigen::Matrix<double, n, 1> b = Eigen::Matrix<double, n, 1>::Zero();
      for (int i = first; i < n; ++i) b[i] = unit(rng);
      const Eigen::Matrix<double, n, 1> truth = llt.solve(b);
      small.solve_in_place(b.data(), first);
      EXPECT_LE(relative_error(b, truth), 1e-11) << "first = " << first;  // cond 1e4: 1e4 eps x small factor
      EXPECT_LE(relative_error(a * b, a * truth), 1e-11);
    }
  }
  // Not positive definite, or NaN: refused (the swimmer throws on it).
  Eigen::Matrix<double, n, n> indefinite = random_spd<n>(rng, 1.0);
  indefinite(n - 1, n - 1) = -1.0;
  nlink::SmallCholesky<n> small;
  EXPECT_FALSE(small.compute(indefinite));
  Eigen::Matrix<double, n, n> not_a_number = random_spd<n>(rng, 1.0);
  not_a_number(n / 2, n / 2) = std::nan("");
  EXPECT_FALSE(small.compute(not_a_number));
}

TEST(NLinkSmallChain, CholeskyMatchesEigensLLT) {
  std::mt19937 rng(31);
  expect_cholesky_matches_eigen<1>(rng);
  expect_cholesky_matches_eigen<4>(rng);  // N = 2
  expect_cholesky_matches_eigen<5>(rng);  // N = 3
  expect_cholesky_matches_eigen<7>(rng);
}

using Point = swimcont_test::NLinkPoint;

// The test's random points (tests/nlink_test_points.hpp).
Point random_point(int links, std::mt19937& rng) {
  constexpr swimcont_test::PointSpread kSmallChainSpread{4.0, 1.0, 1.5, 0.8, 2.0};
  return swimcont_test::random_point(links, rng, kSmallChainSpread);
}

struct Outputs {
  Eigen::VectorXd f, dfdt, g;
  Eigen::MatrixXd dfdz, dfdp, R;
};

// Every output, through every entry point (rhs, observables, evaluate with the whole df/dp, the
// separate Jacobian calls), checked against each other on the way.
template <class Swimmer>
Outputs evaluate_all(const Swimmer& s, const Point& x) {
  const int J = s.joints(), np = s.layout().count();
  Outputs o{Eigen::VectorXd(J), Eigen::VectorXd(J), Eigen::VectorXd(4), Eigen::MatrixXd(J, J), Eigen::MatrixXd(J, np),
            s.resistance(x.z.data(), x.p[nlink::ParameterLayout::drag_ratio])};
  s.evaluate(x.t, x.z.data(), x.p.data(), o.f.data(), o.dfdz.data(), -1, o.dfdp.data(), o.dfdt.data());
  s.observables(x.t, x.z.data(), x.p.data(), o.g.data());
  Eigen::VectorXd f(J), dfdt(J), column(J);
  Eigen::MatrixXd dfdz(J, J), dfdp(J, np);
  s.rhs(x.t, x.z.data(), x.p.data(), f.data());
  s.jacobian_state(x.t, x.z.data(), x.p.data(), dfdz.data());
  s.jacobian_parameters(x.t, x.z.data(), x.p.data(), dfdp.data());
  s.jacobian_time(x.t, x.z.data(), x.p.data(), dfdt.data());
  const double scale = std::max(1.0, o.dfdp.cwiseAbs().maxCoeff());
  // rhs solves R xi = (0, tau) with R's factor, evaluate with derivatives forms X = R^-1 (0; I)
  // and takes X tau: the same f to rounding (a few ulps times R's condition for six links).
  EXPECT_LE((f - o.f).cwiseAbs().maxCoeff(), 1e-14 * std::max(1.0, o.f.cwiseAbs().maxCoeff()));
  EXPECT_LE((dfdz - o.dfdz).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, o.dfdz.cwiseAbs().maxCoeff()));
  EXPECT_LE((dfdp - o.dfdp).cwiseAbs().maxCoeff(), 1e-15 * scale);
  EXPECT_LE((dfdt - o.dfdt).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, o.dfdt.cwiseAbs().maxCoeff()));
  // One column of df/dp at a time (continuation's request), with f, df/dz and df/dt alongside.
  for (int k = 0; k < np; ++k) {
    s.evaluate(x.t, x.z.data(), x.p.data(), f.data(), dfdz.data(), k, column.data(), dfdt.data());
    EXPECT_LE((column - o.dfdp.col(k)).cwiseAbs().maxCoeff(), 1e-15 * scale) << "parameter " << k;
    EXPECT_LE((dfdz - o.dfdz).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, o.dfdz.cwiseAbs().maxCoeff()));
  }
  return o;
}

// The fixed-size kernels against the run-time sized formulation, every reference link.
template <int Links>
void expect_fixed_matches_dynamic(std::mt19937& rng) {
  for (int body_link = 1; body_link <= Links; ++body_link)
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE(std::to_string(Links) + " links, body link " + std::to_string(body_link) + ", trial " +
                   std::to_string(trial));
      const nlink::DenseNLinkSwimmer<Links> fixed(Links, body_link);
      const nlink::DenseNLinkSwimmer<> dynamic(Links, body_link);
      const Point x = random_point(Links, rng);
      const Outputs a = evaluate_all(fixed, x), b = evaluate_all(dynamic, x);
      // R's condition grows with N (lever arms of up to N links; docs/model.md, "Performance and
      // conditioning"), and the solves' rounding with it: 1e-13 for 2 and 3 links, 1e-12 for 6.
      const double tol = Links <= 3 ? 1e-13 : 1e-12;
      EXPECT_LE(relative_error(a.R, b.R), 1e-14);
      EXPECT_LE((a.R - a.R.transpose()).cwiseAbs().maxCoeff(), 0.0);  // both triangles filled
      EXPECT_LE(relative_error(a.f, b.f), tol);
      EXPECT_LE(relative_error(a.g, b.g), tol);
      EXPECT_LE(relative_error(a.dfdz, b.dfdz), tol);
      EXPECT_LE(relative_error(a.dfdp, b.dfdp), tol);
      EXPECT_LE(relative_error(a.dfdt, b.dfdt), tol);
      // The rhs against the long-double solve of the reference (an independent assembly).
      const int J = Links - 1;
      const std::vector<long double> phi(x.z.data(), x.z.data() + J);
      const auto xi = nlink::reference::body_velocity<long double>(
          Links, body_link - 1, phi, nlink::reference::torques<long double>(J, x.t, phi, x.p.data()),
          x.p[nlink::ParameterLayout::drag_ratio]);
      Eigen::VectorXd truth(J);
      for (int j = 0; j < J; ++j) truth[j] = static_cast<double>(xi[3 + j]);
      EXPECT_LE(relative_error(a.f, truth), tol);
    }
}

TEST(NLinkSmallChain, FixedSizeKernelsMatchTheDynamicFormulation) {
  std::mt19937 rng(32);
  expect_fixed_matches_dynamic<2>(rng);
  expect_fixed_matches_dynamic<3>(rng);
  expect_fixed_matches_dynamic<6>(rng);  // the paper's six-link swimmer (cases 7-9)
}

// Changing any parameter between calls at the same shape (the cache keys on phi and drag_ratio
// only) gives a fresh instance's numbers; so does returning to a shape after another one.
template <int Links>
void expect_cache_follows_parameters(std::mt19937& rng) {
  const nlink::DenseNLinkSwimmer<Links> reused(Links, 0);
  const Point x = random_point(Links, rng);
  const int np = reused.layout().count();
  evaluate_all(reused, x);
  for (int k = 0; k < np; ++k) {
    Point y = x;
    y.p[k] += 0.25;
    y.t += 0.1 * k;
    const Outputs a = evaluate_all(reused, y), b = evaluate_all(nlink::DenseNLinkSwimmer<Links>(Links, 0), y);
    EXPECT_EQ(a.f, b.f) << "parameter " << k;
    EXPECT_EQ(a.g, b.g) << "parameter " << k;
    EXPECT_EQ(a.dfdz, b.dfdz) << "parameter " << k;
    EXPECT_EQ(a.dfdp, b.dfdp) << "parameter " << k;
    EXPECT_EQ(a.dfdt, b.dfdt) << "parameter " << k;
  }
  // A shape whose resistance matrix is not positive definite (drag_ratio < 0) throws and leaves
  // no stale cache: the shape before it gives its numbers again.
  Eigen::VectorXd before(Links - 1), after(Links - 1), unused(Links - 1);
  reused.rhs(x.t, x.z.data(), x.p.data(), before.data());
  Point bad = random_point(Links, rng);
  bad.p[nlink::ParameterLayout::drag_ratio] = -10.0;
  EXPECT_THROW(reused.rhs(bad.t, bad.z.data(), bad.p.data(), unused.data()), std::runtime_error);
  reused.rhs(x.t, x.z.data(), x.p.data(), after.data());
  EXPECT_EQ(after, before);
}

TEST(NLinkSmallChain, CacheFollowsParametersAndSurvivesAFailedShape) {
  std::mt19937 rng(33);
  expect_cache_follows_parameters<2>(rng);
  expect_cache_follows_parameters<3>(rng);
  expect_cache_follows_parameters<6>(rng);
}

}  // namespace
}  // namespace swimcont

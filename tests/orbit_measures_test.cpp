// The range of an orbit's states (orbit_state_range, core/orbit_observables.cpp; the amplitudes
// of docs/theory.md section 9): on piecewise polynomials whose extrema are known in closed form,
// and on the case-4 swimmer orbit against the search it replaced (samples, then 40 bisections on
// the derivative through CollocationSystem::evaluate) and against dense sampling.
#include "core/collocation.hpp"
#include "core/ode_integrator.hpp"
#include "core/orbit_observables.hpp"
#include "core/plugin_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swimcont {
namespace {

std::unique_ptr<Model> load_model(const std::string& name, const std::vector<std::pair<std::string, int64_t>>& options = {}) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open(name), options);
}

// p(s) = s (1 - s) (s - a): p(0) = p(1) = 0, extrema where p'(s) = -3 s^2 + 2 (1 + a) s - a = 0.
double cubic(double s, double a) { return s * (1.0 - s) * (s - a); }
double cubic_extremum(double a, double side) {
  return ((1.0 + a) + side * std::sqrt((1.0 + a) * (1.0 + a) - 3.0 * a)) / 3.0;
}

// NCOL 4 reproduces a cubic exactly: the range is the cubic's, to rounding. First state: a = 0.99,
// its maximum 2.5e-5 at s = 0.995, inside the last sample spacing before s = 1, where every sample
// but s = 0 (= s = 1) is negative: found only across the period's start. Second state: a = 0.5,
// extrema +-sqrt(3)/36 at s = 1/2 -+ sqrt(3)/6, between samples.
TEST(OrbitMeasures, StateRangeOfPiecewiseCubicsIsTheirKnownExtrema) {
  const auto model = load_model("duffing");
  const CollocationSystem system(*model, CollocationMesh(10, 4), OrbitSymmetry::none);
  const Eigen::VectorXd u = system.discretise([](double s) { return Eigen::Vector2d(cubic(s, 0.99), cubic(s, 0.5)); });
  Eigen::VectorXd lo, hi;
  orbit_state_range(system, u, lo, hi);
  EXPECT_NEAR(hi[0], cubic(cubic_extremum(0.99, +1), 0.99), 1e-16);
  EXPECT_GT(hi[0], 2e-5);
  EXPECT_NEAR(lo[0], cubic(cubic_extremum(0.99, -1), 0.99), 1e-15);
  EXPECT_NEAR(hi[1], std::sqrt(3.0) / 36.0, 1e-15);
  EXPECT_NEAR(lo[1], -std::sqrt(3.0) / 36.0, 1e-15);
}

// Half period (duffing: S = -1): r(s) = (s - 1/4)(s - 3/5)(s + 1/10) on [0, 1/2], r(1/2) = -r(0),
// extended by z(s + 1/2) = -z(s): the range over the period is +-max |r|, r' = 3 s^2 - 3/2 s + 0.065.
TEST(OrbitMeasures, StateRangeOfAHalfPeriodOrbitIncludesItsSymmetricImage) {
  const auto model = load_model("duffing");
  const CollocationSystem system(*model, CollocationMesh(5, 4, 0.5), OrbitSymmetry::half_period);
  auto r = [](double s) { return (s - 0.25) * (s - 0.6) * (s + 0.1); };
  const Eigen::VectorXd u = system.discretise([&](double s) { return Eigen::Vector2d(r(s), -2.0 * r(s)); });
  Eigen::VectorXd lo, hi;
  orbit_state_range(system, u, lo, hi);
  const double s_max = (1.5 - std::sqrt(2.25 - 0.78)) / 6.0, s_min = (1.5 + std::sqrt(2.25 - 0.78)) / 6.0;
  const double extent = std::max(r(s_max), -r(s_min));
  EXPECT_NEAR(hi[0], extent, 1e-16);
  EXPECT_NEAR(lo[0], -extent, 1e-16);
  EXPECT_NEAR(hi[1], 2.0 * extent, 1e-15);
  EXPECT_NEAR(lo[1], -2.0 * extent, 1e-15);
}

// The search orbit_state_range replaced (until 2026-12): 2 ncol + 1 samples per interval through
// CollocationSystem::evaluate, then 40 bisections on the derivative beside the best sample (not
// across s = 0), a half-period orbit's image by the symmetry afterwards.
void bisection_range(const CollocationSystem& system, const Eigen::VectorXd& u, Eigen::VectorXd& lo,
                     Eigen::VectorXd& hi) {
  const CollocationMesh& mesh = system.mesh();
  const int n = system.state_dimension(), samples = 2 * mesh.ncol();
  lo = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  hi = -lo;
  std::vector<double> s_lo(n, 0.0), s_hi(n, 0.0);
  for (int j = 0; j < mesh.ntst(); ++j)
    for (int k = 0; k <= samples; ++k) {
      const double s = mesh.points()[j] + mesh.width(j) * k / samples;
      const Eigen::VectorXd z = system.evaluate(u, s);
      for (int i = 0; i < n; ++i) {
        if (z[i] < lo[i]) lo[i] = z[i], s_lo[i] = s;
        if (z[i] > hi[i]) hi[i] = z[i], s_hi[i] = s;
      }
    }
  auto refine = [&](int i, double s0, bool maximum) {
    double best = system.evaluate(u, s0)[i];
    for (int side : {-1, +1}) {
      double sigma = 0.0;
      const double h = mesh.width(mesh.locate(std::clamp(s0, 0.0, mesh.span()), sigma));
      double a = s0, b = s0 + side * h / samples;
      if (b < 0.0 || b > mesh.span()) continue;
      double da = system.evaluate_derivative(u, a)[i];
      const double db = system.evaluate_derivative(u, b)[i];
      if ((da > 0) == (db > 0)) continue;
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (a + b);
        const double dm = system.evaluate_derivative(u, m)[i];
        if ((dm > 0) == (da > 0)) a = m, da = dm;
        else b = m;
      }
      const double v = system.evaluate(u, 0.5 * (a + b))[i];
      best = maximum ? std::max(best, v) : std::min(best, v);
    }
    return best;
  };
  for (int i = 0; i < n; ++i) {
    lo[i] = refine(i, s_lo[i], false);
    hi[i] = refine(i, s_hi[i], true);
  }
  if (system.symmetry() == OrbitSymmetry::half_period) {
    const Eigen::VectorXd& sign = *system.model().symmetry_sign();
    for (int i = 0; i < n; ++i)
      if (sign[i] < 0) {
        const double l = lo[i], h = hi[i];
        lo[i] = std::min(l, -h);
        hi[i] = std::max(h, -l);
      }
  }
}

// The case-4 symmetric orbit at omega = 2 (paper, section 3), on the half period and extended to
// the full one: the range agrees with the bisection search to 1e-13 relative (at an extremum the
// value is flat in s: both locate it to rounding), and no sample of a dense grid (20 001 points
// per period) lies outside it.
TEST(OrbitMeasures, StateRangeOfTheCase4OrbitAgreesWithBisectionAndDenseSampling) {
  const auto model = load_model("nlink", {{"links", 3}});
  Eigen::VectorXd p = model->default_parameters();
  for (const auto& [name, value] : {std::pair{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}, {"omega", 2.0}})
    p[model->parameter_index(name)] = value;
  const Eigen::Vector2d guess(-1.154, 0.048);
  const CollocationSystem half(*model, CollocationMesh(50, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = half.discretise([&](double s) {
    return s == 0.0 ? Eigen::VectorXd(guess) : integrate_flow(*model, p, guess, 0.0, s * model->period(p), false).state;
  });
  ASSERT_TRUE(solve_collocation(half, p, u, {1e-12, 30}).converged);
  const CollocationSystem full(*model, half.mesh().doubled(), OrbitSymmetry::none);
  const Eigen::VectorXd u_full = half.transfer(u, full);
  for (const auto* system : {&half, &full}) {
    const Eigen::VectorXd& v = system == &half ? u : u_full;
    Eigen::VectorXd lo, hi, lo_old, hi_old;
    orbit_state_range(*system, v, lo, hi);
    bisection_range(*system, v, lo_old, hi_old);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(hi[i], hi_old[i], 1e-13 * std::abs(hi_old[i])) << "state " << i;
      EXPECT_NEAR(lo[i], lo_old[i], 1e-13 * std::abs(lo_old[i])) << "state " << i;
    }
    constexpr int kDense = 20000;
    Eigen::Vector2d dense_lo = Eigen::Vector2d::Constant(1e300), dense_hi = -dense_lo;
    for (int q = 0; q <= kDense; ++q) {
      const Eigen::VectorXd z = system->evaluate(v, static_cast<double>(q) / kDense);
      dense_lo = dense_lo.cwiseMin(z);
      dense_hi = dense_hi.cwiseMax(z);
    }
    // The grid misses an extremum by at most |z''| (spacing / 2)^2 / 2 < 1e-7 (|z''| < 400 here).
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(dense_hi[i], hi[i] + 1e-15) << "state " << i;
      EXPECT_GE(dense_lo[i], lo[i] - 1e-15) << "state " << i;
      EXPECT_LT(hi[i] - dense_hi[i], 1e-7) << "state " << i;
      EXPECT_LT(dense_lo[i] - lo[i], 1e-7) << "state " << i;
    }
  }
}

}  // namespace
}  // namespace swimcont

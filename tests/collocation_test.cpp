// Collocation of periodic orbits (docs/theory.md sections 1-2): the mesh's quadrature, the convergence
// orders against an exact solution (linear oscillator) and against shooting (Duffing), the
// residual Jacobian and dr/dp against central differences, the half- and full-period
// formulations against each other, and mesh adaptation.
#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <complex>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

// Counts heap allocations (global operator new), to check that linearise allocates nothing
// beyond what the model's own evaluations do. (GCC takes the replaced pair malloc/free for a
// mismatch once std::allocator's calls are inlined; it is not one.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> allocation_count{0};
}  // namespace
void* operator new(std::size_t size) {
  ++allocation_count;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace swimcont {
namespace {

constexpr double kPi = std::numbers::pi;

std::unique_ptr<Model> load_model(const std::string& name) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open(name), {});
}

// x'' + c x' + k x = A cos(omega t): x = Re(A e^{i omega t} / (k - omega^2 + i c omega)).
Eigen::VectorXd linear_oscillator_exact(const Eigen::VectorXd& p, double t) {
  const double omega = p[0], c = p[1], k = p[2], A = p[3];
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> x = A * std::exp(i * omega * t) / (k - omega * omega + i * c * omega);
  Eigen::VectorXd z(2);
  z << x.real(), (i * omega * x).real();
  return z;
}

// Max-norm errors at the mesh points and at the interior nodes of a collocation solution.
struct NodeErrors {
  double mesh = 0.0, interior = 0.0;
};
NodeErrors node_errors(const CollocationSystem& system, const Eigen::VectorXd& u,
                       const std::function<Eigen::VectorXd(double)>& exact) {
  NodeErrors e;
  const std::vector<double> times = system.node_times();
  const int n = system.state_dimension(), ncol = system.mesh().ncol();
  for (size_t q = 0; q < times.size(); ++q) {
    const double err = (u.segment(n * static_cast<int>(q), n) - exact(times[q])).lpNorm<Eigen::Infinity>();
    double& slot = (q % ncol == 0) ? e.mesh : e.interior;
    slot = std::max(slot, err);
  }
  return e;
}

// The orbit of `model` at parameters p sampled at the given normalised times, by integrating
// from a shooting solution with tight tolerances (the independent reference).
std::vector<Eigen::VectorXd> shooting_reference(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0,
                                                const std::vector<double>& s_values) {
  ShootingOptions options;
  options.tolerance = 1e-13;
  options.integrator = {1e-13, 1e-14, 1e-4};
  ShootingResult shot = shoot_periodic_orbit(model, p, z0, OrbitSymmetry::none, options);
  EXPECT_TRUE(shot.converged);
  const double period = model.period(p);
  std::vector<double> times;
  for (double s : s_values) times.push_back(period * s);
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd y = shot.initial_state;
  OdeSystem rhs = [&](double t, const double* z, double* f) { model.rhs(t, z, p.data(), f); };
  if (times.front() > 0.0) times.insert(times.begin(), 0.0);
  const bool skipped_zero = s_values.front() > 0.0;
  integrate(rhs, y, times, [&](double, const Eigen::VectorXd& z) { out.push_back(z); }, options.integrator);
  if (skipped_zero) out.erase(out.begin());
  return out;
}

// log2 of successive error ratios when NTST doubles.
std::string format_orders(const std::vector<int>& ntst, const std::vector<double>& errors, std::vector<double>& orders) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(2);
  for (size_t i = 0; i < ntst.size(); ++i) {
    s << "  NTST " << std::setw(4) << ntst[i] << "  error " << errors[i];
    if (i > 0) {
      orders.push_back(std::log2(errors[i - 1] / errors[i]));
      s << "  order " << std::fixed << std::setprecision(2) << orders.back() << std::scientific;
    }
    s << "\n";
  }
  return s.str();
}

// Checks the observed orders against theory where the finer error is above the round-off
// floor, from the second refinement on (the coarsest mesh is allowed to be pre-asymptotic).
void expect_orders(const std::vector<double>& errors, const std::vector<double>& orders, double theory,
                   double floor, const std::string& what) {
  int checked = 0;
  for (size_t i = 1; i < orders.size(); ++i) {
    if (errors[i + 1] < floor) continue;
    EXPECT_NEAR(orders[i], theory, 0.5) << what << " between refinements " << i << " and " << i + 1;
    ++checked;
  }
  EXPECT_GE(checked, 1) << what << ": too few refinements above the round-off floor " << floor;
}

TEST(CollocationMesh, GaussLegendreQuadratureIsExactToDegree2NcolMinus1) {
  for (int ncol = 2; ncol <= 7; ++ncol) {
    CollocationMesh mesh(3, ncol);
    const Eigen::VectorXd& x = mesh.gauss_points();
    const Eigen::VectorXd& w = mesh.gauss_weights();
    for (int k = 0; k <= 2 * ncol - 1; ++k) {
      double q = 0.0;
      for (int c = 0; c < ncol; ++c) q += w[c] * std::pow(x[c], k);
      EXPECT_NEAR(q, 1.0 / (k + 1), 1e-15) << "ncol " << ncol << " degree " << k;
    }
    // One degree more is not exact (the points are Gauss points, not a higher rule).
    double q = 0.0;
    for (int c = 0; c < ncol; ++c) q += w[c] * std::pow(x[c], 2 * ncol);
    EXPECT_GT(std::abs(q - 1.0 / (2 * ncol + 1)), 1e-12);
  }
  // Tabulated values (Abramowitz & Stegun 25.4.29 mapped to [0, 1]).
  CollocationMesh two(1, 2), three(1, 3);
  EXPECT_NEAR(two.gauss_points()[0], 0.5 - std::sqrt(3.0) / 6.0, 1e-16);
  EXPECT_NEAR(two.gauss_points()[1], 0.5 + std::sqrt(3.0) / 6.0, 1e-16);
  EXPECT_NEAR(three.gauss_points()[0], 0.5 - std::sqrt(15.0) / 10.0, 1e-16);
  EXPECT_NEAR(three.gauss_weights()[0], 5.0 / 18.0, 1e-15);
  EXPECT_NEAR(three.gauss_weights()[1], 8.0 / 18.0, 1e-15);
}

TEST(CollocationMesh, LagrangeBasisReproducesPolynomialsAndTheirDerivatives) {
  for (int ncol = 2; ncol <= 7; ++ncol) {
    CollocationMesh mesh(2, ncol);
    const Eigen::VectorXd& nodes = mesh.nodes();
    ASSERT_EQ(nodes.size(), ncol + 1);
    EXPECT_DOUBLE_EQ(nodes[0], 0.0);
    EXPECT_DOUBLE_EQ(nodes[ncol], 1.0);
    // g(sigma) = (sigma + 0.3)^ncol is reproduced exactly by its interpolant.
    Eigen::VectorXd g(ncol + 1);
    for (int l = 0; l <= ncol; ++l) g[l] = std::pow(nodes[l] + 0.3, ncol);
    for (int c = 0; c < ncol; ++c) {
      const double sigma = mesh.gauss_points()[c];
      EXPECT_NEAR(mesh.basis_at_gauss().row(c).dot(g), std::pow(sigma + 0.3, ncol), 1e-13);
      EXPECT_NEAR(mesh.derivative_at_gauss().row(c).dot(g), ncol * std::pow(sigma + 0.3, ncol - 1), 1e-11);
    }
    EXPECT_NEAR(mesh.basis(0.37).dot(g), std::pow(0.67, ncol), 1e-13);
    EXPECT_NEAR(mesh.basis_derivative(0.37).dot(g), ncol * std::pow(0.67, ncol - 1), 1e-11);
    // Node weights integrate the interpolant exactly: int_0^1 (sigma + 0.3)^ncol.
    const double exact = (std::pow(1.3, ncol + 1) - std::pow(0.3, ncol + 1)) / (ncol + 1);
    EXPECT_NEAR(mesh.node_quadrature_weights().dot(g), exact, 1e-14);
  }
}

TEST(CollocationMesh, LocateAndValidation) {
  CollocationMesh mesh(std::vector<double>{0.0, 0.1, 0.5, 1.0}, 3);
  double sigma = 0.0;
  EXPECT_EQ(mesh.locate(0.3, sigma), 1);
  EXPECT_NEAR(sigma, 0.5, 1e-15);
  EXPECT_EQ(mesh.locate(1.0, sigma), 2);
  EXPECT_NEAR(sigma, 1.0, 1e-15);
  EXPECT_EQ(mesh.locate(0.0, sigma), 0);
  EXPECT_THROW(CollocationMesh(4, 1), Error);
  EXPECT_THROW(CollocationMesh(4, 8), Error);
  EXPECT_THROW(CollocationMesh(std::vector<double>{0.0, 0.5, 0.5, 1.0}, 3), Error);
}

TEST(CollocationMesh, DoubledRepeatsTheHalfPeriodIntervals) {
  const CollocationMesh half(std::vector<double>{0.0, 0.05, 0.2, 0.5}, 4);
  const CollocationMesh full = half.doubled();
  EXPECT_EQ(full.ncol(), 4);
  const std::vector<double> expected{0.0, 0.05, 0.2, 0.5, 0.55, 0.7, 1.0};
  ASSERT_EQ(full.points().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(full.points()[i], expected[i], 1e-15) << i;
  EXPECT_EQ(full.doubled().ntst(), 12);
  EXPECT_EQ(full.doubled().span(), 2.0);
}

// Mesh points converge as h^(2 NCOL), interior nodes as h^(NCOL + 1) (docs/theory.md section 2).
TEST(Collocation, LinearOscillatorConvergesAtTheTheoreticalOrders) {
  auto model = load_model("linear_oscillator");
  const Eigen::VectorXd p = model->default_parameters();
  const double period = model->period(p);
  auto exact = [&](double s) { return linear_oscillator_exact(p, period * s); };
  for (int ncol : {3, 4}) {
    std::vector<int> ntst_values{4, 8, 16, 32, 64};
    std::vector<double> mesh_errors, interior_errors;
    for (int ntst : ntst_values) {
      CollocationSystem system(*model, CollocationMesh(ntst, ncol), OrbitSymmetry::none);
      Eigen::VectorXd u = Eigen::VectorXd::Zero(system.size());
      NewtonReport report = solve_collocation(system, p, u, {1e-13, 5});
      ASSERT_TRUE(report.converged);
      NodeErrors e = node_errors(system, u, exact);
      mesh_errors.push_back(e.mesh);
      interior_errors.push_back(e.interior);
    }
    std::vector<double> mesh_orders, interior_orders;
    std::cout << "linear oscillator, NCOL " << ncol << ", mesh points (theory " << 2 * ncol << "):\n"
              << format_orders(ntst_values, mesh_errors, mesh_orders);
    std::cout << "linear oscillator, NCOL " << ncol << ", interior nodes (theory " << ncol + 1 << "):\n"
              << format_orders(ntst_values, interior_errors, interior_orders);
    RecordProperty("linear_oscillator_ncol" + std::to_string(ncol) + "_mesh_order", std::to_string(mesh_orders.back()));
    expect_orders(mesh_errors, mesh_orders, 2 * ncol, 1e-12, "mesh-point order");
    expect_orders(interior_errors, interior_orders, ncol + 1, 1e-12, "interior order");
  }
}

// Duffing: the same orders against a tight shooting solution; default parameters (small
// amplitude) and a strongly nonlinear, large-amplitude case.
TEST(Collocation, DuffingConvergesAtTheTheoreticalOrdersAgainstShooting) {
  auto model = load_model("duffing");
  struct Case {
    const char* name;
    Eigen::VectorXd p;
  };
  Eigen::VectorXd large = model->default_parameters();
  large[model->parameter_index("b")] = 1.0;
  large[model->parameter_index("A")] = 5.0;
  for (const Case& test : {Case{"default", model->default_parameters()}, Case{"large amplitude", large}}) {
    const Eigen::VectorXd& p = test.p;
    // Settle onto the attracting orbit by simulation, for the shooting guess.
    Flow settle = integrate_flow(*model, p, Eigen::VectorXd::Zero(2), 0.0, 60 * model->period(p), false);
    for (int ncol : {3, 4}) {
      // From where the error is in its asymptotic regime (coarser meshes are pre-asymptotic).
      const bool small = test.p == model->default_parameters();
      const std::vector<int> ntst_values =
          small ? std::vector<int>{8, 16, 32, 64, 128} : std::vector<int>{16, 32, 64, 128, 256};
      std::vector<double> mesh_errors, interior_errors;
      for (int ntst : ntst_values) {
        CollocationSystem system(*model, CollocationMesh(ntst, ncol), OrbitSymmetry::none);
        const std::vector<double> times = system.node_times();
        const std::vector<Eigen::VectorXd> reference = shooting_reference(*model, p, settle.state, times);
        Eigen::VectorXd u(system.size());
        for (size_t q = 0; q < times.size(); ++q) u.segment(2 * q, 2) = reference[q];
        NewtonReport report = solve_collocation(system, p, u, {1e-12, 20});
        ASSERT_TRUE(report.converged) << test.name << " NTST " << ntst;
        NodeErrors e = node_errors(system, u, [&](double s) {
          for (size_t q = 0; q < times.size(); ++q)
            if (times[q] == s) return reference[q];
          return Eigen::VectorXd();
        });
        mesh_errors.push_back(e.mesh);
        interior_errors.push_back(e.interior);
      }
      std::vector<double> mesh_orders, interior_orders;
      std::cout << "Duffing (" << test.name << "), NCOL " << ncol << ", mesh points (theory " << 2 * ncol << "):\n"
                << format_orders(ntst_values, mesh_errors, mesh_orders);
      std::cout << "Duffing (" << test.name << "), NCOL " << ncol << ", interior nodes (theory " << ncol + 1 << "):\n"
                << format_orders(ntst_values, interior_errors, interior_orders);
      // The shooting reference is good to ~1e-13 (the NCOL 4 errors level off there): orders
      // are checked above 1e-12.
      expect_orders(mesh_errors, mesh_orders, 2 * ncol, 1e-12, std::string("Duffing ") + test.name + " mesh-point order");
      expect_orders(interior_errors, interior_orders, ncol + 1, 1e-12,
                    std::string("Duffing ") + test.name + " interior order");
    }
  }
}

// A perturbed orbit, so that the Jacobian is tested away from a solution.
Eigen::VectorXd perturbed_guess(const CollocationSystem& system) {
  Eigen::VectorXd u = system.discretise([](double s) {
    Eigen::VectorXd z(2);
    z << 0.8 * std::cos(2 * kPi * s) + 0.1, -0.6 * std::sin(2 * kPi * s) + 0.05 * std::cos(4 * kPi * s);
    return z;
  });
  for (int i = 0; i < u.size(); ++i) u[i] += 0.01 * std::sin(1.7 * i);
  return u;
}

TEST(Collocation, JacobianAndParameterDerivativesMatchCentralDifferences) {
  auto model = load_model("duffing");
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("omega")] = 1.3;
  const double h = 1e-6;
  // Entries are O(1) (the equations are scaled by the interval width); central differences
  // have error O(h^2 f''') + O(eps / h) ~ 1e-10.
  const double tolerance = 1e-8;
  struct Setup {
    int ntst, ncol;
    OrbitSymmetry symmetry;
  };
  // NCOL 4 with two states takes linearise_interval's fully unrolled path, the others the loops.
  for (const Setup& setup : {Setup{3, 3, OrbitSymmetry::none}, Setup{1, 4, OrbitSymmetry::none},
                             Setup{2, 2, OrbitSymmetry::half_period}, Setup{1, 3, OrbitSymmetry::half_period},
                             Setup{3, 4, OrbitSymmetry::none}, Setup{2, 4, OrbitSymmetry::half_period}}) {
    const double span = setup.symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
    std::vector<double> points{0.0};
    for (int j = 1; j <= setup.ntst; ++j) points.push_back(span * std::pow(static_cast<double>(j) / setup.ntst, 1.3));
    points.back() = span;
    CollocationSystem system(*model, CollocationMesh(points, setup.ncol), setup.symmetry);
    const Eigen::VectorXd u = perturbed_guess(system);
    Eigen::SparseMatrix<double> jacobian;
    Eigen::VectorXd r, r_check, r_plus, r_minus;
    system.linearise(u, p, -1, nullptr, jacobian, r);
    system.residual(u, p, r_check);
    EXPECT_LT((r - r_check).lpNorm<Eigen::Infinity>(), 1e-15);
    const Eigen::MatrixXd dense = Eigen::MatrixXd(jacobian);
    for (int col = 0; col < system.size(); ++col) {
      Eigen::VectorXd du = Eigen::VectorXd::Zero(system.size());
      du[col] = h;
      system.residual(u + du, p, r_plus);
      system.residual(u - du, p, r_minus);
      EXPECT_LT(((r_plus - r_minus) / (2 * h) - dense.col(col)).lpNorm<Eigen::Infinity>(), tolerance)
          << "column " << col << " ntst " << setup.ntst;
    }
    const Eigen::MatrixXd dr_dp = system.parameter_derivatives(u, p);
    for (int k = 0; k < model->parameter_count(); ++k) {
      Eigen::VectorXd dp = Eigen::VectorXd::Zero(p.size());
      dp[k] = h;
      system.residual(u, p + dp, r_plus);
      system.residual(u, p - dp, r_minus);
      EXPECT_LT(((r_plus - r_minus) / (2 * h) - dr_dp.col(k)).lpNorm<Eigen::Infinity>(), tolerance)
          << "parameter " << model->parameters()[k].name;
      // Bordered: the top-left block is the unbordered Jacobian, column `size` is dr/dp_k,
      // row `size` is the border row.
      Eigen::VectorXd border(system.size() + 1);
      for (int i = 0; i <= system.size(); ++i) border[i] = std::cos(0.3 * i + k);
      Eigen::SparseMatrix<double> bordered;
      Eigen::VectorXd rb;
      system.linearise(u, p, k, &border, bordered, rb);
      const Eigen::MatrixXd db = Eigen::MatrixXd(bordered);
      EXPECT_EQ(db.rows(), system.size() + 1);
      EXPECT_LT((db.topLeftCorner(system.size(), system.size()) - dense).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_LT((db.col(system.size()).head(system.size()) - dr_dp.col(k)).lpNorm<Eigen::Infinity>(), 1e-14);
      EXPECT_LT((db.row(system.size()).transpose() - border).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_LT((rb - r).lpNorm<Eigen::Infinity>(), 1e-15);
    }
  }
}

TEST(Collocation, PatternIsBuiltOnceAndReused) {
  auto model = load_model("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem system(*model, CollocationMesh(6, 4), OrbitSymmetry::none);
  Eigen::VectorXd u = perturbed_guess(system), r;
  Eigen::SparseMatrix<double> jacobian;
  system.linearise(u, p, -1, nullptr, jacobian, r);
  const double* values = jacobian.valuePtr();
  const int* rows = jacobian.innerIndexPtr();
  u *= 1.1;
  system.linearise(u, p, -1, nullptr, jacobian, r);
  EXPECT_EQ(jacobian.valuePtr(), values);  // the same arrays, values overwritten
  EXPECT_EQ(jacobian.innerIndexPtr(), rows);
  Eigen::SparseMatrix<double> fresh;
  system.linearise(u, p, -1, nullptr, fresh, r);
  EXPECT_EQ((Eigen::MatrixXd(fresh) - Eigen::MatrixXd(jacobian)).lpNorm<Eigen::Infinity>(), 0.0);
}

// Once the pattern exists, linearise allocates nothing itself: the allocations during a call
// are exactly those of the model evaluations it makes (the SDK's automatic differentiation
// allocates; an analytic plugin need not).
TEST(Collocation, LineariseAllocatesNothingBeyondTheModel) {
  auto model = load_model("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem system(*model, CollocationMesh(5, 3), OrbitSymmetry::none);
  const Eigen::VectorXd u = perturbed_guess(system);
  Eigen::SparseMatrix<double> jacobian, bordered;
  Eigen::VectorXd residual(system.size()), border = Eigen::VectorXd::Ones(system.size() + 1);
  system.linearise(u, p, -1, nullptr, jacobian, residual);
  system.linearise(u, p, 0, &border, bordered, residual);
  const int points = 5 * 3;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2), f(2), ft(2);
  Eigen::MatrixXd fz(2, 2), fp(2, p.size());
  for (int bordered_call = 0; bordered_call < 2; ++bordered_call) {
    const long before_model = allocation_count;
    for (int q = 0; q < points; ++q)
      model->evaluate(0.1 * q, z.data(), p.data(), f.data(), fz.data(), bordered_call ? fp.data() : nullptr,
                      bordered_call ? ft.data() : nullptr);
    const long model_allocations = allocation_count - before_model;
    const long before = allocation_count;
    if (bordered_call)
      system.linearise(u, p, 0, &border, bordered, residual);
    else
      system.linearise(u, p, -1, nullptr, jacobian, residual);
    EXPECT_EQ(allocation_count - before, model_allocations) << (bordered_call ? "bordered" : "unbordered");
  }
}

// Duffing's orbit at default parameters is symmetric, z(s + 1/2) = -z(s): the half-period
// problem on NTST/2 intervals and the full problem on NTST uniform intervals discretise it
// identically, so they agree to round-off, and the half solution extended by symmetry is a
// solution of the full problem.
TEST(Collocation, HalfAndFullPeriodFormulationsGiveTheSameSymmetricOrbit) {
  auto model = load_model("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem full(*model, CollocationMesh(40, 4), OrbitSymmetry::none);
  CollocationSystem half(*model, CollocationMesh(20, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u_full = perturbed_guess(full), u_half = perturbed_guess(half);
  ASSERT_TRUE(solve_collocation(full, p, u_full, {1e-12, 20}).converged);
  ASSERT_TRUE(solve_collocation(half, p, u_half, {1e-12, 20}).converged);
  double difference = 0.0, asymmetry = 0.0;
  for (int q = 0; q <= 200; ++q) {
    const double s = q / 200.0;
    difference = std::max(difference, (full.evaluate(u_full, s) - half.evaluate(u_half, s)).lpNorm<Eigen::Infinity>());
    asymmetry = std::max(asymmetry, (full.evaluate(u_full, std::fmod(s + 0.5, 1.0)) + full.evaluate(u_full, s))
                                        .lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(difference, 1e-11);
  EXPECT_LT(asymmetry, 1e-11);
  const Eigen::VectorXd extended = half.transfer(u_half, full);
  Eigen::VectorXd r;
  full.residual(extended, p, r);
  EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-12);
  // The derivative at s and at its image: dz/ds(s + 1/2) = S dz/ds(s).
  EXPECT_LT((half.evaluate_derivative(u_half, 0.8) + half.evaluate_derivative(u_half, 0.3)).norm(), 1e-12);
  EXPECT_LT((full.evaluate_derivative(u_full, 0.8) - half.evaluate_derivative(u_half, 0.8)).norm(), 1e-9);
}

TEST(Collocation, HalfPeriodNeedsASymmetricModelAndHalfSpan) {
  auto model = load_model("duffing");
  EXPECT_THROW(CollocationSystem(*model, CollocationMesh(4, 4), OrbitSymmetry::half_period), Error);
  EXPECT_THROW(CollocationSystem(*model, CollocationMesh(4, 4, 0.5), OrbitSymmetry::none), Error);
}

TEST(Collocation, InnerProductWeightsIntegrateOverTheSpan) {
  auto model = load_model("duffing");
  // a(s) = (cos 2 pi s, sin 4 pi s): int_0^1 a . a ds = 1/2 + 1/2 = 1; over [0, 1/2]: 1/2.
  auto a = [](double s) {
    Eigen::VectorXd z(2);
    z << std::cos(2 * kPi * s), std::sin(4 * kPi * s);
    return z;
  };
  for (double span : {1.0, 0.5}) {
    std::vector<double> points;
    const int ntst = 40;
    for (int j = 0; j <= ntst; ++j) points.push_back(span * (j + 0.3 * std::sin(2 * kPi * j / ntst) / kPi) / ntst);
    CollocationSystem system(*model, CollocationMesh(points, 4),
                             span == 1.0 ? OrbitSymmetry::none : OrbitSymmetry::half_period);
    const Eigen::VectorXd u = system.discretise(a);
    const double integral = (system.inner_product_weights().array() * u.array() * u.array()).sum();
    EXPECT_NEAR(integral, span, 1e-7) << "span " << span;  // interpolation error h^5 of a smooth integrand
  }
}

TEST(Collocation, TransferToAnotherMeshInterpolatesToTheMeshOrder) {
  auto model = load_model("linear_oscillator");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem coarse(*model, CollocationMesh(20, 4), OrbitSymmetry::none);
  CollocationSystem fine(*model, CollocationMesh(33, 3), OrbitSymmetry::none);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(coarse.size());
  ASSERT_TRUE(solve_collocation(coarse, p, u).converged);
  const Eigen::VectorXd moved = coarse.transfer(u, fine);
  const double period = model->period(p);
  const std::vector<double> times = fine.node_times();
  for (size_t q = 0; q < times.size(); ++q)
    EXPECT_LT((moved.segment(2 * q, 2) - linear_oscillator_exact(p, period * times[q])).norm(), 1e-6);
}

// Duffing with a large cubic term, strong forcing and damping (a unique, symmetric, stable
// orbit with fast and slow phases): an adapted mesh beats the uniform one of the same size,
// and stays better when adapted again (also with NTST changing).
TEST(Collocation, AdaptedMeshEquidistributesAndReducesTheError) {
  auto model = load_model("duffing");
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("c")] = 2.0;
  p[model->parameter_index("b")] = 4.0;
  p[model->parameter_index("A")] = 40.0;
  p[model->parameter_index("omega")] = 0.5;
  const int ncol = 4;
  Flow settle = integrate_flow(*model, p, Eigen::VectorXd::Zero(2), 0.0, 80 * model->period(p), false);
  // Max error over all nodes (the uniform error, which the estimate equidistributes).
  auto max_error = [&](const CollocationSystem& system, const Eigen::VectorXd& u) {
    const std::vector<double> times = system.node_times();
    const std::vector<Eigen::VectorXd> ref = shooting_reference(*model, p, settle.state, times);
    double e = 0.0;
    for (size_t q = 0; q < times.size(); ++q) e = std::max(e, (u.segment(2 * q, 2) - ref[q]).lpNorm<Eigen::Infinity>());
    return e;
  };
  for (OrbitSymmetry symmetry : {OrbitSymmetry::none, OrbitSymmetry::half_period}) {
    const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
    const int ntst = symmetry == OrbitSymmetry::none ? 40 : 20;
    CollocationSystem uniform(*model, CollocationMesh(ntst, ncol, span), symmetry);
    const std::vector<double> uniform_times = uniform.node_times();
    const std::vector<Eigen::VectorXd> ref = shooting_reference(*model, p, settle.state, uniform_times);
    Eigen::VectorXd u(uniform.size());
    for (size_t q = 0; q < uniform_times.size(); ++q) u.segment(2 * q, 2) = ref[q];
    ASSERT_TRUE(solve_collocation(uniform, p, u, {1e-11, 30}).converged);
    const double uniform_error = max_error(uniform, u);

    CollocationSystem system = uniform;
    std::vector<double> errors;
    for (int pass = 0; pass < 4; ++pass) {
      const int new_ntst = pass == 2 ? ntst + 3 : ntst;  // one pass changes NTST
      CollocationSystem adapted(*model, adapt_mesh(system, u, new_ntst), symmetry);
      EXPECT_EQ(adapted.mesh().ntst(), new_ntst);
      EXPECT_EQ(adapted.mesh().points().front(), 0.0);
      EXPECT_EQ(adapted.mesh().points().back(), span);
      u = system.transfer(u, adapted);
      ASSERT_TRUE(solve_collocation(adapted, p, u, {1e-11, 30}).converged) << "pass " << pass;
      errors.push_back(max_error(adapted, u));
      system = adapted;
    }
    double hmin = span, hmax = 0.0;
    for (int j = 0; j < system.mesh().ntst(); ++j) {
      hmin = std::min(hmin, system.mesh().width(j));
      hmax = std::max(hmax, system.mesh().width(j));
    }
    std::cout << "adaptation (" << (span == 1.0 ? "full" : "half") << " period, NTST " << ntst
              << "): uniform-mesh error " << uniform_error << ", after passes 1-4:";
    for (double e : errors) std::cout << " " << e;
    std::cout << "; widths " << hmin << " .. " << hmax << "\n";
    EXPECT_GT(hmax / hmin, 1.5);  // the mesh did adapt
    for (size_t pass = 0; pass < errors.size(); ++pass)
      EXPECT_LT(errors[pass], 0.3 * uniform_error) << "pass " << pass + 1;
  }
}

}  // namespace
}  // namespace swimcont

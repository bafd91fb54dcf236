// The condensation solver (core/condensation_solver.hpp) against KLU and a dense partial-
// pivoting LU on the collocation Jacobians it is made for: bordered (as pseudo-arclength
// continuation assembles them) and unbordered, on the swimmer (case 4, multipliers up to
// ~1.05; case 1 at low omega, a multiplier ~1e-40) and on Duffing orbits, including at a
// fold, where the unbordered Jacobian is singular and only the bordered one is not.
#include "continuation/continuation.hpp"
#include "core/collocation.hpp"
#include "core/condensation_solver.hpp"
#include "core/errors.hpp"
#include "core/floquet.hpp"
#include "core/plugin_loader.hpp"
#include "core/starting_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <iostream>
#include <numbers>

namespace swimcont {
namespace {

std::unique_ptr<Model> load(const std::string& name, std::vector<std::pair<std::string, int64_t>> options = {}) {
  return PluginLoader::instantiate(PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open(name), options);
}

Eigen::VectorXd with(const Model& model, const std::vector<std::pair<const char*, double>>& values) {
  Eigen::VectorXd p = model.default_parameters();
  for (const auto& [name, value] : values) p[model.parameter_index(name)] = value;
  return p;
}

// A generic right-hand side: no structure a solver could exploit by accident.
Eigen::VectorXd generic_vector(int size) {
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = std::sin(1.0 + 0.7 * i) + 0.1 * std::cos(3.1 * i);
  return v;
}

// The pseudo-arclength border at a point: the weighted tangent direction of continuation
// (here the unit vector of (u, 1) in the continuation inner product), as the corrector uses it.
Eigen::VectorXd arclength_border(const CollocationSystem& system, const Eigen::VectorXd& direction) {
  Eigen::VectorXd border(system.size() + 1);
  border.head(system.size()) = system.inner_product_weights().cwiseProduct(direction.head(system.size()));
  border[system.size()] = direction[system.size()];
  return border / border.norm();
}

struct Comparison {
  double to_klu = 0.0;    // |x_condensation - x_klu|_inf / |x_klu|_inf
  double to_dense = 0.0;  // the same against a dense partial-pivoting LU
  double residual = 0.0;  // |A x - b|_inf / (|A|_inf |x|_inf)
};

// Solves A x = b with condensation, KLU and a dense LU, two right-hand sides per
// factorisation (the corrector's update and the tangent), and compares.
Comparison compare(const CollocationSystem& system, const Eigen::SparseMatrix<double>& a) {
  auto condensation = make_condensation_solver(system);
  EXPECT_EQ(condensation->name(), "condensation");
  auto klu = make_sparse_linear_solver("klu");
  condensation->analyze(a);
  condensation->factorize(a);
  klu->analyze(a);
  klu->factorize(a);
  const Eigen::MatrixXd dense(a);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dense);
  Comparison c;
  Eigen::VectorXd tangent_rhs = Eigen::VectorXd::Zero(a.rows());
  tangent_rhs[a.rows() - 1] = 1.0;
  for (const Eigen::VectorXd& b : {generic_vector(static_cast<int>(a.rows())), tangent_rhs}) {
    const Eigen::VectorXd x = condensation->solve(b), x_klu = klu->solve(b), x_dense = lu.solve(b);
    const double scale = x_klu.lpNorm<Eigen::Infinity>();
    c.to_klu = std::max(c.to_klu, (x - x_klu).lpNorm<Eigen::Infinity>() / scale);
    c.to_dense = std::max(c.to_dense, (x - x_dense).lpNorm<Eigen::Infinity>() / scale);
    const double norm_a = dense.cwiseAbs().rowwise().sum().maxCoeff();
    c.residual = std::max(c.residual, (a * x - b).lpNorm<Eigen::Infinity>() / (norm_a * x.lpNorm<Eigen::Infinity>()));
  }
  return c;
}

// Round-off of a solve: relative to the solution, and the backward error (residual).
constexpr double kForwardTolerance = 1e-10;
constexpr double kBackwardTolerance = 1e-14;

void expect_round_off(const Comparison& c, const std::string& what) {
  std::cout << "  " << what << ": vs KLU " << c.to_klu << ", vs dense " << c.to_dense << ", backward error "
            << c.residual << "\n";
  EXPECT_LT(c.to_klu, kForwardTolerance) << what;
  EXPECT_LT(c.to_dense, kForwardTolerance) << what;
  EXPECT_LT(c.residual, kBackwardTolerance) << what;
}

// A converged orbit and its bordered (omega free) and unbordered Jacobians compared.
void compare_at_orbit(const Model& model, const Eigen::VectorXd& p, OrbitSymmetry symmetry, int ntst,
                      const std::string& what, double* smallest_multiplier = nullptr, int ncol = 4) {
  const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
  CollocationSystem system(model, CollocationMesh(ntst, ncol, span), symmetry);
  Eigen::VectorXd u = orbit_from_initial_state(system, p, Eigen::VectorXd::Zero(model.state_dimension()), 10);
  NewtonOptions options;
  options.linear_solver = "condensation";
  ASSERT_TRUE(solve_collocation(system, p, u, options).converged) << what;
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  system.linearise(u, p, -1, nullptr, jacobian, residual);
  const FloquetMultipliers mu = symmetry == OrbitSymmetry::none
                                    ? floquet_multipliers(system.period_map_jacobian(jacobian))
                                    : floquet_multipliers_from_half_map(system.period_map_jacobian(jacobian));
  std::cout << "  " << what << ": |multipliers| " << mu.values.cwiseAbs().transpose() << "\n";
  if (smallest_multiplier) *smallest_multiplier = mu.values.cwiseAbs().minCoeff();
  expect_round_off(compare(system, jacobian), what + ", unbordered");
  Eigen::VectorXd direction(system.size() + 1);
  direction << u, 1.0;
  const Eigen::VectorXd border = arclength_border(system, direction);
  system.linearise(u, p, model.frequency_parameter(), &border, jacobian, residual);
  expect_round_off(compare(system, jacobian), what + ", bordered");
}

TEST(CondensationSolver, MatchesKluOnSwimmerCase4Orbits) {
  auto model = load("nlink", {{"links", 3}});
  for (double omega : {2.0, 0.3, 9.0}) {
    const Eigen::VectorXd p = with(*model, {{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}, {"omega", omega}});
    compare_at_orbit(*model, p, OrbitSymmetry::half_period, 50, "case 4 half, omega " + std::to_string(omega));
    compare_at_orbit(*model, p, OrbitSymmetry::none, 100, "case 4 full, omega " + std::to_string(omega));
  }
}

// The blocks of two- and five-state systems at NCOL 4 are eliminated by kernels with every size
// fixed at compile time, all others by the general loops: both against KLU, at the NCOL around 4,
// with three states (four links) and with five (six links: the fixed kernels, half and full period).
TEST(CondensationSolver, MatchesKluAtOtherNcolAndStateCounts) {
  auto three_links = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p3 =
      with(*three_links, {{"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}, {"omega", 2.0}});
  for (int ncol : {2, 3, 5, 7})
    compare_at_orbit(*three_links, p3, OrbitSymmetry::half_period, 30, "case 4 half, NCOL " + std::to_string(ncol),
                     nullptr, ncol);
  auto four_links = load("nlink", {{"links", 4}});
  const Eigen::VectorXd p4 = with(*four_links, {{"A_1", 0.5}, {"omega", 2.0}});
  compare_at_orbit(*four_links, p4, OrbitSymmetry::none, 30, "four links, NCOL 4");
  auto six_links = load("nlink", {{"links", 6}, {"body_link", 1}});
  const Eigen::VectorXd p6 = with(*six_links, {{"A_1", 1.0}, {"k_1", 0.01}, {"omega", 0.7}});
  compare_at_orbit(*six_links, p6, OrbitSymmetry::half_period, 30, "six links half, NCOL 4");
  compare_at_orbit(*six_links, p6, OrbitSymmetry::none, 30, "six links full, NCOL 4");
  compare_at_orbit(*six_links, p6, OrbitSymmetry::half_period, 30, "six links half, NCOL 5", nullptr, 5);
}

// Case 1 at low omega: the orbit contracts by a factor ~1e-40 per period. A solver that
// eliminated parts of the time chain backwards would lose every digit here.
TEST(CondensationSolver, MatchesKluOnAStronglyContractingSwimmerOrbit) {
  auto model = load("nlink", {{"links", 3}});
  const Eigen::VectorXd p = with(*model, {{"A_1", 0.5}, {"A_2", 0.5}, {"k_1", 1.0}, {"k_2", 1.0}, {"omega", 0.05},
                                          {"gamma_2", std::numbers::pi / 2}});
  double smallest = 1.0;
  compare_at_orbit(*model, p, OrbitSymmetry::none, 100, "case 1 full, omega 0.05", &smallest);
  EXPECT_LT(smallest, 1e-30);  // the test is about such an orbit
}

// The strongly damped linear oscillator of sparse_linear_solver_test (c = 30: multipliers
// e^-0.4 and e^-188), on which diagonal-preference pivoting loses every digit.
TEST(CondensationSolver, MatchesKluOnAStronglyDampedOscillator) {
  auto model = load("linear_oscillator");
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("c")] = 30.0;
  double smallest = 1.0;
  compare_at_orbit(*model, p, OrbitSymmetry::none, 60, "damped oscillator full", &smallest);
  EXPECT_LT(smallest, 1e-80);
  compare_at_orbit(*model, p, OrbitSymmetry::half_period, 60, "damped oscillator half");
}

// A long chain: 36 links, 35 states, so each interval's 105 interior unknowns and each mesh
// point's 35 in step 2 take the blocked elimination (32 or more pivots), with a partial last
// panel in both. Solves against KLU and a dense LU, and the period map from the factors
// (condensed_period_map, the multipliers' source) against the one condensed from the matrix.
TEST(CondensationSolver, MatchesKluOnALongChain) {
  auto model = load("nlink", {{"links", 36}, {"body_link", 1}});
  const Eigen::VectorXd p = with(*model, {{"A_1", 1.0}, {"omega", 1.0}});
  compare_at_orbit(*model, p, OrbitSymmetry::none, 6, "36 links full");
  CollocationSystem system(*model, CollocationMesh(6, 4), OrbitSymmetry::none);
  const Eigen::VectorXd u = orbit_from_initial_state(system, p, Eigen::VectorXd::Zero(model->state_dimension()), 10);
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  system.linearise(u, p, -1, nullptr, jacobian, residual);
  auto solver = make_condensation_solver(system);
  solver->analyze(jacobian);
  solver->factorize(jacobian);
  Eigen::MatrixXd from_factors;
  ASSERT_TRUE(condensed_period_map(*solver, from_factors));
  const Eigen::MatrixXd from_matrix = system.period_map_jacobian(jacobian);
  const double difference = (from_factors - from_matrix).norm() / from_matrix.norm();
  std::cout << "  36 links: period map from the factors against the matrix's, relative " << difference << "\n";
  EXPECT_LT(difference, kForwardTolerance);
}

TEST(CondensationSolver, MatchesKluOnDuffingAtAFold) {
  auto model = load("duffing");
  Eigen::VectorXd p = with(*model, {{"c", 0.1}, {"b", 1.0}, {"A", 2.5}});
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(40, 4, 0.5), OrbitSymmetry::half_period);
  Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 100);
  ContinuationSettings s;
  s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
  s.parameter = "omega";
  s.lower = 0.5;
  s.upper = 5.0;
  s.ds = 0.05;
  s.ds_max = 0.2;
  s.linear_solver = "klu";
  ContinuationRun run(*model, p, s);
  const Branch& b = run.trace(system, u);
  const SpecialPoint* fold = nullptr;
  for (const auto& sp : b.special_points)
    if (sp.type == SpecialPointType::fold) fold = &sp;
  ASSERT_NE(fold, nullptr) << b.stop_message;
  const CollocationSystem& at = *fold->point.system;
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  // The unbordered Jacobian is singular at the fold: DP has the eigenvalue +1 (docs/theory.md section 5).
  at.linearise(fold->point.u, fold->point.p, -1, nullptr, jacobian, residual);
  const Eigen::VectorXcd eig = at.period_map_jacobian(jacobian).eigenvalues();
  double to_one = 1.0;
  for (Eigen::Index i = 0; i < eig.size(); ++i) to_one = std::min(to_one, std::abs(eig[i] - 1.0));
  EXPECT_LT(to_one, 1e-6);
  // The bordered one, with the continuation border (the tangent), is not; condensation solves it.
  const Eigen::VectorXd border = arclength_border(at, fold->point.tangent);
  at.linearise(fold->point.u, fold->point.p, model->frequency_parameter(), &border, jacobian, residual);
  expect_round_off(compare(at, jacobian), "Duffing at the fold omega = " + std::to_string(fold->point.p[0]));
}

// The whole continuation with either solver: the same folds, to the location tolerance.
TEST(CondensationSolver, ContinuationFindsTheSameFoldsAsWithKlu) {
  auto model = load("duffing");
  Eigen::VectorXd p = with(*model, {{"c", 0.1}, {"b", 1.0}, {"A", 2.5}});
  auto system = std::make_shared<CollocationSystem>(*model, CollocationMesh(40, 4, 0.5), OrbitSymmetry::half_period);
  const Eigen::VectorXd u = orbit_from_initial_state(*system, p, Eigen::VectorXd::Zero(2), 100);
  std::vector<std::vector<double>> folds;
  for (const char* solver : {"klu", "condensation"}) {
    ContinuationSettings s;
    s.adapt_mesh_every = 0;  // a fixed mesh: the checks below were set on it
    s.parameter = "omega";
    s.lower = 0.5;
    s.upper = 5.0;
    s.ds = 0.05;
    s.ds_max = 0.2;
    s.linear_solver = solver;
    ContinuationRun run(*model, p, s);
    const Branch& b = run.trace(system, u);
    folds.emplace_back();
    for (const auto& sp : b.special_points)
      if (sp.type == SpecialPointType::fold) folds.back().push_back(sp.point.p[model->frequency_parameter()]);
  }
  ASSERT_EQ(folds[0].size(), 2u);
  ASSERT_EQ(folds[1].size(), folds[0].size());
  // Each run locates to locate_tolerance (1e-8): the two may differ by twice that.
  for (size_t i = 0; i < folds[0].size(); ++i) EXPECT_NEAR(folds[1][i], folds[0][i], 2e-8) << "fold " << i;
}

TEST(CondensationSolver, MatchesKluOnDuffingFullPeriod) {
  auto model = load("duffing");
  compare_at_orbit(*model, model->default_parameters(), OrbitSymmetry::none, 30, "Duffing full");
  compare_at_orbit(*model, model->default_parameters(), OrbitSymmetry::half_period, 30, "Duffing half");
}

TEST(CondensationSolver, NewtonGivesTheSameOrbitAsKlu) {
  auto model = load("duffing");
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem system(*model, CollocationMesh(30, 4), OrbitSymmetry::none);
  Eigen::VectorXd u_klu = Eigen::VectorXd::Zero(system.size()), u = u_klu;
  NewtonOptions options;
  options.tolerance = 1e-12;
  options.linear_solver = "klu";
  ASSERT_TRUE(solve_collocation(system, p, u_klu, options).converged);
  options.linear_solver = "condensation";
  ASSERT_TRUE(solve_collocation(system, p, u, options).converged);
  EXPECT_LT((u - u_klu).lpNorm<Eigen::Infinity>(), 1e-13);
}

TEST(CondensationSolver, RefusesForeignMatricesAndSingularOnes) {
  auto model = load("duffing");
  CollocationSystem system(*model, CollocationMesh(10, 4), OrbitSymmetry::none);
  auto solver = make_collocation_linear_solver("condensation", system);
  Eigen::SparseMatrix<double> identity(system.size(), system.size());
  identity.setIdentity();
  identity.makeCompressed();
  EXPECT_THROW(solver->analyze(identity), Error);
  // A matrix of the right pattern with every value zero has no pivot.
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  system.linearise(Eigen::VectorXd::Zero(system.size()), model->default_parameters(), -1, nullptr, jacobian, residual);
  std::fill(jacobian.valuePtr(), jacobian.valuePtr() + jacobian.nonZeros(), 0.0);
  EXPECT_THROW(solver->factorize(jacobian), NumericalError);
  // One mesh interval: its blocks share positions in the matrix; KLU takes over.
  CollocationSystem single(*model, CollocationMesh(1, 4), OrbitSymmetry::none);
  EXPECT_EQ(make_collocation_linear_solver("condensation", single)->name(), "klu");
  EXPECT_THROW(make_collocation_linear_solver("no_such_solver", system), Error);
}

}  // namespace
}  // namespace swimcont

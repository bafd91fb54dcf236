// The sparse LU behind Newton: KLU and UMFPACK against a dense solve and against each other,
// refactorisation with the pattern reused (and its fallback when an old pivot vanishes),
// singular matrices, and the determinant's sign.
#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"
#include "core/sparse_linear_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <random>

namespace swimcont {
namespace {

// A random sparse non-symmetric matrix with a given pattern density, made nonsingular by a
// diagonal shift unless `shift` is 0.
Eigen::SparseMatrix<double> random_sparse(int n, double density, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0), coin(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < n; ++i) {
    triplets.emplace_back(i, i, shift * (value(rng) > 0 ? 1.0 : -1.0) + value(rng));
    for (int j = 0; j < n; ++j)
      if (i != j && coin(rng) < density) triplets.emplace_back(i, j, value(rng));
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(triplets.begin(), triplets.end());
  m.makeCompressed();
  return m;
}

TEST(SparseLinearSolver, KluAndUmfpackMatchADenseSolve) {
  for (const std::string name : {"klu", "umfpack"}) {
    auto solver = make_sparse_linear_solver(name);
    EXPECT_EQ(solver->name(), name);
    Eigen::SparseMatrix<double> m = random_sparse(60, 0.08, 3.0, 7);
    solver->analyze(m);
    for (int round = 0; round < 3; ++round) {
      // New values on the same pattern: refactorisation.
      for (int q = 0; q < m.nonZeros(); ++q) m.valuePtr()[q] *= 1.0 + 0.3 * std::sin(q + round);
      solver->factorize(m);
      const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(60, -1.0, 2.0);
      const Eigen::MatrixXd dense = Eigen::MatrixXd(m);
      const Eigen::VectorXd expected = dense.partialPivLu().solve(b);
      EXPECT_LT((solver->solve(b) - expected).norm(), 1e-12 * expected.norm()) << name << " round " << round;
      const double det = dense.determinant();
      EXPECT_EQ(solver->determinant_sign(), det > 0 ? 1 : -1) << name << " round " << round;
    }
  }
}

TEST(SparseLinearSolver, DeterminantSignFollowsRowSwaps) {
  for (const std::string name : {"klu", "umfpack"}) {
    for (unsigned seed = 1; seed <= 10; ++seed) {
      Eigen::SparseMatrix<double> m = random_sparse(25, 0.15, 0.5, seed);  // pivoting is needed
      auto solver = make_sparse_linear_solver(name);
      solver->analyze(m);
      solver->factorize(m);
      const double det = Eigen::MatrixXd(m).determinant();
      EXPECT_EQ(solver->determinant_sign(), det > 0 ? 1 : -1) << name << " seed " << seed;
    }
  }
}

TEST(SparseLinearSolver, KluRefactorisationFallsBackWhenAPivotVanishes) {
  // [[1, 1], [1, 2]] then [[0, 1], [1, 2]] on the same pattern: the first factorisation pivots
  // on the diagonal, which is zero in the second matrix.
  std::vector<Eigen::Triplet<double>> triplets{{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 2.0}};
  Eigen::SparseMatrix<double> m(2, 2);
  m.setFromTriplets(triplets.begin(), triplets.end());
  m.makeCompressed();
  auto solver = make_sparse_linear_solver("klu");
  solver->analyze(m);
  solver->factorize(m);
  m.coeffRef(0, 0) = 0.0;
  solver->factorize(m);
  const Eigen::VectorXd x = solver->solve(Eigen::Vector2d(1.0, 4.0));  // x = (2, 1)
  EXPECT_NEAR(x[0], 2.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
  EXPECT_EQ(solver->determinant_sign(), -1);
}

TEST(SparseLinearSolver, SingularMatrixRaisesNumericalError) {
  for (const std::string name : {"klu", "umfpack"}) {
    // Rows 0 and 1 are equal.
    std::vector<Eigen::Triplet<double>> triplets{{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.0}, {1, 1, 2.0}, {2, 2, 1.0}};
    Eigen::SparseMatrix<double> m(3, 3);
    m.setFromTriplets(triplets.begin(), triplets.end());
    m.makeCompressed();
    auto solver = make_sparse_linear_solver(name);
    solver->analyze(m);
    EXPECT_THROW(solver->factorize(m), NumericalError) << name;
    // A later nonsingular matrix on the same pattern factorises again.
    m.coeffRef(1, 1) = 3.0;
    EXPECT_NO_THROW(solver->factorize(m)) << name;
  }
  EXPECT_THROW(make_sparse_linear_solver("no_such_solver"), Error);
}

// A strongly damped oscillator (c = 30: Floquet multipliers e^-0.4 and e^-188): with the
// solvers' default diagonal-preference pivoting the sparse LU of its collocation Jacobian
// eliminates parts of the time chain backwards and loses every digit; with strict partial
// pivoting it agrees with a dense partial-pivoting LU.
TEST(SparseLinearSolver, StronglyContractingOrbitIsSolvedAccurately) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  auto model = PluginLoader::instantiate(loader.open("linear_oscillator"), {});
  Eigen::VectorXd p = model->default_parameters();
  p[model->parameter_index("c")] = 30.0;
  for (OrbitSymmetry symmetry : {OrbitSymmetry::none, OrbitSymmetry::half_period}) {
    const double span = symmetry == OrbitSymmetry::none ? 1.0 : 0.5;
    CollocationSystem system(*model, CollocationMesh(60, 4, span), symmetry);
    Eigen::VectorXd u = system.discretise([](double s) { return Eigen::Vector2d(std::cos(6.0 * s), std::sin(6.0 * s)); });
    Eigen::SparseMatrix<double> jacobian;
    Eigen::VectorXd residual;
    system.linearise(u, p, -1, nullptr, jacobian, residual);
    const Eigen::VectorXd expected = Eigen::MatrixXd(jacobian).partialPivLu().solve(residual);
    for (const std::string name : {"klu", "umfpack"}) {
      auto solver = make_sparse_linear_solver(name);
      solver->analyze(jacobian);
      solver->factorize(jacobian);
      EXPECT_LT((solver->solve(residual) - expected).lpNorm<Eigen::Infinity>(),
                1e-12 * expected.lpNorm<Eigen::Infinity>())
          << name << (symmetry == OrbitSymmetry::none ? " full" : " half");
    }
  }
}

TEST(SparseLinearSolver, CollocationNewtonGivesTheSameOrbitWithBothSolvers) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  auto model = PluginLoader::instantiate(loader.open("duffing"), {});
  const Eigen::VectorXd p = model->default_parameters();
  CollocationSystem system(*model, CollocationMesh(30, 4), OrbitSymmetry::none);
  Eigen::VectorXd u_klu = Eigen::VectorXd::Zero(system.size()), u_umfpack = u_klu;
  NewtonOptions options;
  options.tolerance = 1e-12;
  options.linear_solver = "klu";
  ASSERT_TRUE(solve_collocation(system, p, u_klu, options).converged);
  options.linear_solver = "umfpack";
  ASSERT_TRUE(solve_collocation(system, p, u_umfpack, options).converged);
  EXPECT_LT((u_klu - u_umfpack).lpNorm<Eigen::Infinity>(), 1e-13);
  // And on the bordered Jacobian (dense last row and column), both agree with a dense solve.
  Eigen::SparseMatrix<double> bordered;
  Eigen::VectorXd residual;
  Eigen::VectorXd border = system.inner_product_weights();
  border.conservativeResize(system.size() + 1);
  border[system.size()] = 1.0;
  system.linearise(u_klu, p, model->frequency_parameter(), &border, bordered, residual);
  Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(system.size() + 1, 0.0, 1.0);
  const Eigen::VectorXd expected = Eigen::MatrixXd(bordered).partialPivLu().solve(rhs);
  for (const std::string name : {"klu", "umfpack"}) {
    auto solver = make_sparse_linear_solver(name);
    solver->analyze(bordered);
    solver->factorize(bordered);
    EXPECT_LT((solver->solve(rhs) - expected).norm(), 1e-10 * expected.norm()) << name;
  }
}

}  // namespace
}  // namespace swimcont

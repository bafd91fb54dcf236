// SparseLinearSolver: the small interface behind which the Newton steps' sparse LU lives, so
// that solvers can be measured side by side. analyze() once per sparsity pattern (a mesh),
// factorize() per Newton iteration, solve() per right-hand side.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <string>
#include <vector>

namespace swimcont {

class SparseLinearSolver {
 public:
  virtual ~SparseLinearSolver() = default;
  virtual std::string name() const = 0;
  // Symbolic analysis of the pattern; must be called again when the pattern changes.
  virtual void analyze(const Eigen::SparseMatrix<double>& matrix) = 0;
  // Numeric factorisation; throws NumericalError when the matrix is singular.
  virtual void factorize(const Eigen::SparseMatrix<double>& matrix) = 0;
  virtual Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const = 0;
  // The same into x (resized to the system's size), which a solver may fill without allocating
  // once x has that size (condensation does); x must not be rhs.
  virtual void solve_into(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) const { x = solve(rhs); }
  // Sign of the determinant of the last factorised matrix (+1, -1, or 0 if unknown).
  virtual int determinant_sign() const { return 0; }
};

// "klu" (default: fastest refactorisation measured here; klu_refactor reuses the pivot sequence,
// with a fresh factorisation when its rcond estimate drops), "umfpack" (iterative refinement
// off). Both use strict partial pivoting: the libraries' default diagonal preference loses
// every digit on collocation Jacobians of strongly contracting orbits (sparse_linear_solver.cpp).
// Unknown names throw Error.
std::unique_ptr<SparseLinearSolver> make_sparse_linear_solver(const std::string& name);

// The names a collocation Newton accepts (make_collocation_linear_solver, condensation_solver.hpp):
// "condensation", "klu", "umfpack". Every settings check and option table reads this list.
const std::vector<std::string>& linear_solver_names();
// "" for a name of that list, else the problem as a SettingsViolation says it ("is one of
// condensation, klu, umfpack, not 'lu'").
std::string linear_solver_name_problem(const std::string& name);

}  // namespace swimcont

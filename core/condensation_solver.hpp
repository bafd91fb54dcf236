// The structured LU of a collocation Jacobian (docs/theory.md section 2), behind SparseLinearSolver so that
// Newton and the continuation use it like KLU or UMFPACK: "condensation".
//
// It solves the matrices CollocationSystem::linearise assembles, unbordered (Newton at fixed
// parameters) or bordered (pseudo-arclength: one extra column dr/dlambda, one dense last row),
// by Gaussian elimination with partial pivoting in an order that follows the structure:
//  1. per mesh interval, the n (ncol - 1) interior node values, pivoting among the interval's
//     n ncol rows (the only rows in which they appear): n rows remain, coupling the interval's
//     two end values (and lambda);
//  2. the mesh-point values x_1, ..., x_{NTST-1} in turn, pivoting among the 2n rows in which
//     x_j appears (the n rows left over so far and interval j's n): the pivot search spans two
//     neighbouring intervals, so growing and decaying modes are both eliminated stably (no
//     transition matrix, no product of them, is ever formed);
//  3. an (n + 1) x (n + 1) system in (x_0, lambda), or n x n unbordered, solved with partial
//     pivoting over its rows, the border row included.
// Every step is an ordinary elimination of one unknown by one equation of the whole matrix, so
// the result is that of Gaussian elimination of the bordered matrix itself: at a fold, where
// the unbordered Jacobian is singular, the bordered one is not, and neither is any pivot here.
// The border row takes no part in the pivot search until step 3 (its updates are carried along).
//
// Cost: O(NTST (n ncol)^2 n ncol) flops per factorisation, no fill beyond the fixed dense
// blocks, linear in NTST; the library overhead of a general sparse LU disappears. Blocks with
// 32 or more pivots (long chains: n (NCOL - 1) >= 32 interior unknowns per interval, or n >= 32
// states in step 2) are eliminated blocked, most of the flops in matrix products (measured in
// docs/benchmarks.md, "Long chains"); smaller ones by the plain loop, bit for bit as before, with
// every size fixed at compile time for n = 2 states at NCOL 4 (the paper's swimmers: the same
// operations, unrolled; docs/benchmarks.md, "The assembly and the condensation for small systems").
// Measured against KLU and UMFPACK in docs/benchmarks.md. determinant_sign() is not provided (0).
// Solves may follow one factorisation any number of times (the corrector, then the tangent).
#pragma once

#include "core/collocation.hpp"
#include "core/sparse_linear_solver.hpp"

#include <memory>
#include <string>

namespace swimcont {

// Condensation for matrices assembled by `system` (which must outlive the solver). With
// NTST < 2 (two blocks of the single interval share their positions in the matrix) this
// returns KLU instead.
std::unique_ptr<SparseLinearSolver> make_condensation_solver(const CollocationSystem& system);

// The Jacobian of the period map (CollocationSystem::period_map_jacobian: the monodromy, or the
// half map S dz(1/2)/dz(0)) of the orbit at which `solver` last factorised, from its factors
// alone: step 1 leaves per interval the n equations E_j x_j + F_j x_{j+1} = ... in the mesh
// points, so T_j = -F_j^-1 E_j (n x n solves) and the map is their product (docs/theory.md
// section 2). No model evaluation and no further factorisation of the collocation matrix: the
// multipliers of a converged point from its last Newton iteration. False (map untouched) when
// `solver` is not a factorised condensation solver.
bool condensed_period_map(const SparseLinearSolver& solver, Eigen::MatrixXd& map);

// "condensation" (make_condensation_solver), or any name make_sparse_linear_solver knows.
std::unique_ptr<SparseLinearSolver> make_collocation_linear_solver(const std::string& name,
                                                                   const CollocationSystem& system);

}  // namespace swimcont

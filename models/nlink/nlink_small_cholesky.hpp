// R = L L^T for a compile-time size n: the dense N-link formulation's factorisation for the
// plugin's short chains (nlink_dense.hpp; n = N + 2 = 4 and 5 for N = 2, 3). Every loop has a
// compile-time length the compiler unrolls; Eigen's LLT runs its generic column-segment code at
// every size, about 3x these instructions at 5 x 5 (docs/benchmarks.md, "The N-link model's
// evaluation for small chains"). The algorithm is the textbook column-by-column Cholesky (the
// same as Eigen's unblocked one), so the factor agrees with Eigen's to rounding
// (tests/nlink_small_chain_test.cpp).
#pragma once

#include <cmath>

namespace swimcont::nlink {

template <int n>
class SmallCholesky {
  static_assert(n >= 1, "SmallCholesky needs a compile-time size");

 public:
  // Factorises the symmetric matrix whose lower triangle a(i, j), i >= j, holds (the upper one
  // is not read). False unless it is positive definite (a NaN pivot is refused too).
  template <class Matrix>
  bool compute(const Matrix& a) {
#pragma GCC unroll 8
    for (int j = 0; j < n; ++j) {
      double pivot = a(j, j);
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) pivot -= l_[j][k] * l_[j][k];
      if (!(pivot > 0.0)) return false;
      // The reciprocal once: the solves multiply by it (a division costs several multiplications).
      inverse_diagonal_[j] = 1.0 / std::sqrt(pivot);
#pragma GCC unroll 8
      for (int i = j + 1; i < n; ++i) {
        double s = a(i, j);
#pragma GCC unroll 8
        for (int k = 0; k < j; ++k) s -= l_[i][k] * l_[j][k];
        l_[i][j] = s * inverse_diagonal_[j];
      }
    }
    return true;
  }

  // Solves L L^T x = b in place, for b zero in rows 0..first-1 (the forward sweep starts at
  // `first`: R xi = (0, tau) and the columns of X = R^{-1}(0; I) have zero leading rows).
  void solve_in_place(double* b, int first = 0) const {
#pragma GCC unroll 8
    for (int i = first; i < n; ++i) {
      double s = b[i];
#pragma GCC unroll 8
      for (int k = first; k < i; ++k) s -= l_[i][k] * b[k];
      b[i] = s * inverse_diagonal_[i];
    }
#pragma GCC unroll 8
    for (int i = n - 1; i >= 0; --i) {
      double s = b[i];
#pragma GCC unroll 8
      for (int k = i + 1; k < n; ++k) s -= l_[k][i] * b[k];
      b[i] = s * inverse_diagonal_[i];
    }
  }

  // L's entry (i, j), i > j (its diagonal is 1 / inverse_diagonal(j)); for the tests.
  double lower(int i, int j) const { return i == j ? 1.0 / inverse_diagonal_[j] : i > j ? l_[i][j] : 0.0; }

 private:
  double l_[n][n] = {};           // strictly lower part of L
  double inverse_diagonal_[n] = {};  // 1 / L(j, j)
};

}  // namespace swimcont::nlink

#include "core/sparse_linear_solver.hpp"

#include "core/errors.hpp"

#include <klu.h>
#include <umfpack.h>

#include <cmath>
#include <string>
#include <vector>

namespace swimcont {

namespace {

void require_square_compressed(const Eigen::SparseMatrix<double>& matrix, const char* who) {
  if (matrix.rows() != matrix.cols()) throw Error(std::string(who) + ": the matrix must be square");
  if (!matrix.isCompressed()) throw Error(std::string(who) + ": the matrix must be in compressed (CSC) form");
}

// Parity of a permutation (+1 even, -1 odd), by counting its cycles; `seen` is workspace.
int permutation_parity(const int* perm, int n, std::vector<char>& seen) {
  seen.assign(n, 0);
  int cycles = 0;
  for (int i = 0; i < n; ++i) {
    if (seen[i]) continue;
    ++cycles;
    for (int k = i; !seen[k]; k = perm[k]) seen[k] = 1;
  }
  return ((n - cycles) % 2 == 0) ? 1 : -1;
}

// Both solvers use strict partial pivoting (pivot tolerance 1) instead of their default
// diagonal preference (KLU tol 1e-3, UMFPACK symmetric-strategy tolerance 1e-3): on collocation
// Jacobians of strongly contracting orbits (the swimmer's case 1 has a Floquet multiplier
// ~1e-40) diagonal pivots amount to eliminating parts of the time chain backwards, whose error
// growth is the inverse multiplier: measured there, a solve with the default tolerances had a
// residual of 1e14 (pivot growth 1e-41), with tolerance 1 it agrees with a dense partial-
// pivoting LU to round-off, at the same cost.
constexpr double kPivotTolerance = 1.0;

// KLU (SuiteSparse): BTF + AMD ordering once per pattern, then klu_refactor, which reuses the
// previous pivot sequence and is much cheaper than a fresh factorisation. The refactorisation
// cannot re-pivot, so when its crude reciprocal condition estimate falls far below that of the
// last fresh factorisation (a pivot has become small), the matrix is factorised afresh.
class KluSolver final : public SparseLinearSolver {
 public:
  KluSolver() {
    klu_defaults(&common_);
    common_.tol = kPivotTolerance;
    common_.halt_if_singular = 0;  // a singular matrix is reported by status, the factors freed here
  }
  ~KluSolver() override { release(); }

  std::string name() const override { return "klu"; }

  void analyze(const Eigen::SparseMatrix<double>& matrix) override {
    require_square_compressed(matrix, "klu analyze");
    release();
    n_ = static_cast<int>(matrix.rows());
    nnz_ = static_cast<long>(matrix.nonZeros());
    symbolic_ = klu_analyze(n_, const_cast<int*>(matrix.outerIndexPtr()), const_cast<int*>(matrix.innerIndexPtr()),
                            &common_);
    if (!symbolic_) throw NumericalError("KLU symbolic analysis failed (status " + std::to_string(common_.status) + ")");
  }

  void factorize(const Eigen::SparseMatrix<double>& matrix) override {
    require_square_compressed(matrix, "klu factorize");
    if (!symbolic_ || matrix.rows() != n_ || static_cast<long>(matrix.nonZeros()) != nnz_) analyze(matrix);
    int* ap = const_cast<int*>(matrix.outerIndexPtr());
    int* ai = const_cast<int*>(matrix.innerIndexPtr());
    double* ax = const_cast<double*>(matrix.valuePtr());
    if (numeric_) {
      // The pivot sequence of the last fresh factorisation may not suit the new values (the
      // border row of pseudo-arclength changes every step): accept the refactorisation only if
      // its reciprocal pivot growth stays close to the fresh one's (an inaccurate LU makes
      // Newton converge linearly, seen along asymmetric swimmer branches), else re-pivot.
      const int ok = klu_refactor(ap, ai, ax, symbolic_, numeric_, &common_);
      if (ok && common_.status == KLU_OK && klu_rcond(symbolic_, numeric_, &common_) &&
          common_.rcond >= kRefactorRcondRatio * fresh_rcond_ && common_.rcond > 0.0 &&
          klu_rgrowth(ap, ai, ax, symbolic_, numeric_, &common_) &&
          common_.rgrowth >= kRefactorGrowthRatio * fresh_rgrowth_)
        return;
      klu_free_numeric(&numeric_, &common_);
    }
    numeric_ = klu_factor(ap, ai, ax, symbolic_, &common_);
    if (!numeric_ || common_.status != KLU_OK) {
      const int status = common_.status;
      if (numeric_) klu_free_numeric(&numeric_, &common_);
      throw NumericalError(status == KLU_SINGULAR ? "KLU: the matrix is singular"
                                                  : "KLU factorisation failed (status " + std::to_string(status) + ")");
    }
    // KLU does not always flag an exactly zero pivot (seen with SuiteSparse 5.12 in the last
    // column of a BTF block); its rcond estimate min |U_ii| / max |U_ii| does.
    klu_rcond(symbolic_, numeric_, &common_);
    fresh_rcond_ = common_.rcond;
    klu_rgrowth(ap, ai, ax, symbolic_, numeric_, &common_);
    fresh_rgrowth_ = common_.rgrowth;
    if (!(fresh_rcond_ > 0.0) || !std::isfinite(fresh_rcond_)) {
      klu_free_numeric(&numeric_, &common_);
      throw NumericalError("KLU: the matrix is singular (a zero pivot)");
    }
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const override {
    if (!numeric_) throw Error("klu solve: no factorisation");
    if (rhs.size() != n_) throw Error("klu solve: the right-hand side has the wrong length");
    Eigen::VectorXd x = rhs;
    if (!klu_solve(symbolic_, numeric_, n_, 1, x.data(), &common_))
      throw NumericalError("KLU solve failed (status " + std::to_string(common_.status) + ")");
    return x;
  }

  // det(A) = det(P)^-1 det(Q)^-1 prod(Rs)^-1 prod(diag U) for P R A Q = L U (unit L, BTF blocks);
  // the row scale factors are positive, so the sign is that of the two parities times diag U's.
  int determinant_sign() const override {
    if (!numeric_) return 0;
    const double* udiag = static_cast<const double*>(numeric_->Udiag);
    int sign = 1;
    for (int i = 0; i < n_; ++i) {
      if (udiag[i] == 0.0 || !std::isfinite(udiag[i])) return 0;
      if (udiag[i] < 0.0) sign = -sign;
    }
    sign *= permutation_parity(numeric_->Pnum, n_, seen_);
    sign *= permutation_parity(symbolic_->Q, n_, seen_);
    return sign;
  }

 private:
  // A refactorisation whose rcond estimate drops below this fraction of the last fresh
  // factorisation's is redone with pivoting.
  static constexpr double kRefactorRcondRatio = 1e-3;
  // ... or whose reciprocal pivot growth drops below this fraction of the fresh one's.
  static constexpr double kRefactorGrowthRatio = 0.1;

  void release() {
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
  }
  mutable klu_common common_{};
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  int n_ = 0;
  long nnz_ = -1;
  double fresh_rcond_ = 0.0;
  double fresh_rgrowth_ = 0.0;
  mutable std::vector<char> seen_;
};

// UMFPACK: symbolic analysis once per pattern, numeric factorisation per call, solves without
// iterative refinement (Newton corrects the last digits itself; refinement costs 6x a solve).
class UmfpackSolver final : public SparseLinearSolver {
 public:
  UmfpackSolver() {
    umfpack_di_defaults(control_);
    control_[UMFPACK_IRSTEP] = 0;
    control_[UMFPACK_PIVOT_TOLERANCE] = kPivotTolerance;
    control_[UMFPACK_SYM_PIVOT_TOLERANCE] = kPivotTolerance;
  }
  ~UmfpackSolver() override { release(); }

  std::string name() const override { return "umfpack"; }

  void analyze(const Eigen::SparseMatrix<double>& matrix) override {
    require_square_compressed(matrix, "umfpack analyze");
    release();
    n_ = static_cast<int>(matrix.rows());
    nnz_ = static_cast<long>(matrix.nonZeros());
    const int status = umfpack_di_symbolic(n_, n_, matrix.outerIndexPtr(), matrix.innerIndexPtr(), matrix.valuePtr(),
                                           &symbolic_, control_, info_);
    if (status != UMFPACK_OK) {
      symbolic_ = nullptr;
      throw NumericalError("UMFPACK symbolic analysis failed (status " + std::to_string(status) + ")");
    }
    work_index_.resize(n_);
    work_.resize(n_);
  }

  void factorize(const Eigen::SparseMatrix<double>& matrix) override {
    require_square_compressed(matrix, "umfpack factorize");
    if (!symbolic_ || matrix.rows() != n_ || static_cast<long>(matrix.nonZeros()) != nnz_) analyze(matrix);
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    const int status = umfpack_di_numeric(matrix.outerIndexPtr(), matrix.innerIndexPtr(), matrix.valuePtr(), symbolic_,
                                          &numeric_, control_, info_);
    if (status != UMFPACK_OK) {
      if (numeric_) umfpack_di_free_numeric(&numeric_);
      throw NumericalError(status == UMFPACK_WARNING_singular_matrix
                               ? "UMFPACK: the matrix is singular"
                               : "UMFPACK numeric factorisation failed (status " + std::to_string(status) + ")");
    }
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const override {
    if (!numeric_) throw Error("umfpack solve: no factorisation");
    if (rhs.size() != n_) throw Error("umfpack solve: the right-hand side has the wrong length");
    Eigen::VectorXd x(n_);
    // Without iterative refinement the matrix itself is not needed (UMFPACK accepts null pointers).
    const int status = umfpack_di_wsolve(UMFPACK_A, nullptr, nullptr, nullptr, x.data(), rhs.data(), numeric_, control_,
                                         info_, work_index_.data(), work_.data());
    if (status != UMFPACK_OK) throw NumericalError("UMFPACK solve failed (status " + std::to_string(status) + ")");
    return x;
  }

  int determinant_sign() const override {
    if (!numeric_) return 0;
    double mantissa = 0.0, exponent = 0.0;
    if (umfpack_di_get_determinant(&mantissa, &exponent, numeric_, info_) != UMFPACK_OK) return 0;
    return mantissa > 0.0 ? 1 : (mantissa < 0.0 ? -1 : 0);
  }

 private:
  void release() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }
  double control_[UMFPACK_CONTROL];
  mutable double info_[UMFPACK_INFO];
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  int n_ = 0;
  long nnz_ = -1;
  mutable std::vector<int> work_index_;
  mutable std::vector<double> work_;
};

}  // namespace

std::unique_ptr<SparseLinearSolver> make_sparse_linear_solver(const std::string& name) {
  if (name == "klu") return std::make_unique<KluSolver>();
  if (name == "umfpack") return std::make_unique<UmfpackSolver>();
  throw Error("unknown sparse linear solver '" + name + "' (known: klu, umfpack)");
}

}  // namespace swimcont

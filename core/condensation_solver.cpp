#include "core/condensation_solver.hpp"

#include "core/errors.hpp"
#include "core/thread_pool.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace swimcont {

namespace {

// Partial pivoting: the row i >= k of the largest |a_ik| in column ak (the first of equals), and
// that magnitude in `best`.
inline int pivot_row(const double* ak, int k, int rows, double& best) {
  int p = k;
  best = std::abs(ak[k]);
  for (int i = k + 1; i < rows; ++i)
    if (std::abs(ak[i]) > best) best = std::abs(ak[i]), p = i;
  return p;
}

// Gaussian elimination with partial pivoting of the first `pivots` columns of a column-major
// rows x cols matrix `a` (leading dimension rows), in LAPACK's getrf layout: every interchange
// swaps whole rows (all cols columns), so that P a = L U on the pivot columns with the unit
// lower L's multipliers below the diagonal, U on and above it, and the trailing columns updated
// (L^-1 P a there). Returns the first column without a nonzero pivot, or -1.
// Rows, Cols, Pivots > 0 fix those sizes at compile time (the small blocks of few-state models,
// where loop overhead would otherwise cost more than the arithmetic: with all three fixed the
// loops unroll completely); 0 takes them from the arguments. The operations, and their order for
// each entry, are the same whatever is fixed: the results are bit for bit equal.
template <int Rows, int Cols = 0, int Pivots = 0>
int eliminate_rows(double* a, int runtime_rows, int runtime_cols, int runtime_pivots, int* pivot_rows) {
  const int rows = Rows > 0 ? Rows : runtime_rows;
  const int cols = Cols > 0 ? Cols : runtime_cols;
  const int pivots = Pivots > 0 ? Pivots : runtime_pivots;
#pragma GCC unroll 16
  for (int k = 0; k < pivots; ++k) {
    double* ak = a + static_cast<size_t>(k) * rows;
    double best = 0.0;
    const int p = pivot_row(ak, k, rows, best);
    pivot_rows[k] = p;
    if (!(best > 0.0) || !std::isfinite(best)) return k;
    if (p != k)
      for (int c = 0; c < cols; ++c) std::swap(a[static_cast<size_t>(c) * rows + k], a[static_cast<size_t>(c) * rows + p]);
    const double inverse = 1.0 / ak[k];
    for (int i = k + 1; i < rows; ++i) ak[i] *= inverse;
    for (int c = k + 1; c < cols; ++c) {
      double* ac = a + static_cast<size_t>(c) * rows;
      const double f = ac[k];
      if (f == 0.0) continue;
      for (int i = k + 1; i < rows; ++i) ac[i] -= ak[i] * f;
    }
  }
  return -1;
}

// Panel width of the blocked elimination, and the pivot count from which it is used (measured:
// below about 32 pivots the blocked form gains nothing). Every block of the examples stays below
// it (n <= 5 states, NCOL <= 7: at most 30 interior unknowns per interval), so their results are
// bit for bit those of the unblocked loop above.
constexpr int kPanel = 16;
constexpr int kBlockedFrom = 32;

// The same elimination, blocked (right-looking, as LAPACK's dgetrf): a panel of kPanel columns
// is eliminated with rank-1 updates of the panel only, its interchanges are applied to the
// other columns, then U12 := L11^-1 A12 and A22 -= L21 U12, a matrix product (Eigen's
// cache-blocked kernel) in place of kPanel passes of rank-1 updates over the whole trailing
// matrix. The same pivots in exact arithmetic; the factors differ from the unblocked ones by
// rounding only (the updates of an entry are summed in another order). Eigen packs the
// product's operands into stack buffers (kPanel x at most 636 columns at N = 128, under its
// 128 KB limit): no heap allocation (callgrind at N = 96: no malloc below this function).
int eliminate_blocked(double* a, int rows, int cols, int pivots, int* pivot_rows) {
  using Matrix = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Matrix m(a, rows, cols, Eigen::OuterStride<>(rows));
  auto swap_rows = [&](int k, int p, int begin, int end) {
    for (int c = begin; c < end; ++c) std::swap(a[static_cast<size_t>(c) * rows + k], a[static_cast<size_t>(c) * rows + p]);
  };
  for (int k0 = 0; k0 < pivots; k0 += kPanel) {
    const int b = std::min(kPanel, pivots - k0), end = k0 + b;
    for (int k = k0; k < end; ++k) {
      double* ak = a + static_cast<size_t>(k) * rows;
      double best = 0.0;
      const int p = pivot_row(ak, k, rows, best);
      pivot_rows[k] = p;
      if (!(best > 0.0) || !std::isfinite(best)) return k;
      if (p != k) swap_rows(k, p, k0, end);
      const double inverse = 1.0 / ak[k];
      for (int i = k + 1; i < rows; ++i) ak[i] *= inverse;
      for (int c = k + 1; c < end; ++c) {
        double* ac = a + static_cast<size_t>(c) * rows;
        const double f = ac[k];
        if (f == 0.0) continue;
        for (int i = k + 1; i < rows; ++i) ac[i] -= ak[i] * f;
      }
    }
    for (int k = k0; k < end; ++k)
      if (pivot_rows[k] != k) {
        swap_rows(k, pivot_rows[k], 0, k0);
        swap_rows(k, pivot_rows[k], end, cols);
      }
    const int right = cols - end, below = rows - end;
    if (right == 0) continue;
    auto u12 = m.block(k0, end, b, right);
    m.block(k0, k0, b, b).triangularView<Eigen::UnitLower>().solveInPlace(u12);
    if (below > 0) m.block(end, end, below, right).noalias() -= m.block(end, k0, below, b) * u12;
  }
  return -1;
}

// The elimination of one block of the condensation of an n-state system at NCOL (n = 0: any),
// bordered (E = 1) or not: the interval's interior (n NCOL rows, n (NCOL - 1) pivots, columns
// [interior | x_j | x_{j+1} | lambda]), the coupling of two mesh points (2n rows, n pivots,
// [x_j | x_0 | x_{j+1} | lambda]) or the final system ((n + E) square).
enum class Block { interval, coupling, final };
using Elimination = int (*)(double* a, int rows, int cols, int pivots, int* pivot_rows);

int eliminate(double* a, int rows, int cols, int pivots, int* pivot_rows) {
  if (pivots >= kBlockedFrom) return eliminate_blocked(a, rows, cols, pivots, pivot_rows);
  switch (rows) {
    case 2: return eliminate_rows<2>(a, rows, cols, pivots, pivot_rows);
    case 3: return eliminate_rows<3>(a, rows, cols, pivots, pivot_rows);
    case 4: return eliminate_rows<4>(a, rows, cols, pivots, pivot_rows);
    case 5: return eliminate_rows<5>(a, rows, cols, pivots, pivot_rows);
    case 6: return eliminate_rows<6>(a, rows, cols, pivots, pivot_rows);
    case 8: return eliminate_rows<8>(a, rows, cols, pivots, pivot_rows);
    case 10: return eliminate_rows<10>(a, rows, cols, pivots, pivot_rows);
    case 12: return eliminate_rows<12>(a, rows, cols, pivots, pivot_rows);
    case 16: return eliminate_rows<16>(a, rows, cols, pivots, pivot_rows);
    default: return eliminate_rows<0>(a, rows, cols, pivots, pivot_rows);
  }
}

// Fully fixed sizes for the block `B` of an N-state system at NCOL, bordered or not (E).
template <int N, int NCOL, int E, Block B>
int eliminate_fixed(double* a, int, int, int, int* pivot_rows) {
  constexpr int rows = B == Block::interval ? N * NCOL : B == Block::coupling ? 2 * N : N + E;
  constexpr int pivots = B == Block::interval ? N * (NCOL - 1) : B == Block::coupling ? N : N + E;
  constexpr int cols = B == Block::interval ? N * (NCOL - 1) + 2 * N + E : B == Block::coupling ? 3 * N + E : N + E;
  return eliminate_rows<rows, cols, pivots>(a, rows, cols, pivots, pivot_rows);
}

template <int N, int NCOL, int E>
Elimination fixed_elimination(Block block) {
  switch (block) {
    case Block::interval: return &eliminate_fixed<N, NCOL, E, Block::interval>;
    case Block::coupling: return &eliminate_fixed<N, NCOL, E, Block::coupling>;
    default: return &eliminate_fixed<N, NCOL, E, Block::final>;
  }
}

// The elimination for `block` of an n-state system at ncol, bordered or not: a fully unrolled
// one for the paper's swimmers at the NCOL their examples use (4): n = 2 states (three links, or
// Purcell's swimmer) and n = 5 (six links, cases 7-9); else the general one. The solve's
// substitutions likewise (for the interval and coupling blocks, which do not depend on the border).
constexpr int kFixedNcol = 4;
int fixed_states(int n, int ncol) { return ncol == kFixedNcol && (n == 2 || n == 5) ? n : 0; }
template <int N>
Elimination fixed_elimination_for(Block block, bool bordered) {
  return bordered ? fixed_elimination<N, kFixedNcol, 1>(block) : fixed_elimination<N, kFixedNcol, 0>(block);
}
Elimination elimination_for(Block block, int n, int ncol, bool bordered) {
  switch (fixed_states(n, ncol)) {
    case 2: return fixed_elimination_for<2>(block, bordered);
    case 5: return fixed_elimination_for<5>(block, bordered);
    default: return &eliminate;
  }
}

// The same interchanges and multipliers applied to a vector r (length rows): P r, then L^-1.
// (For the unblocked factors this is, operation for operation, the interleaved replay of the
// elimination: each entry sees the same subtractions in the same order.)
// Rows, Pivots > 0 fix those sizes at compile time (as in eliminate_rows: the same operations).
template <int Rows = 0, int Pivots = 0>
void apply_elimination(const double* a, int runtime_rows, int runtime_pivots, const int* pivot_rows, double* r) {
  const int rows = Rows > 0 ? Rows : runtime_rows;
  const int pivots = Pivots > 0 ? Pivots : runtime_pivots;
  for (int k = 0; k < pivots; ++k)
    if (pivot_rows[k] != k) std::swap(r[k], r[pivot_rows[k]]);
#pragma GCC unroll 16
  for (int k = 0; k < pivots; ++k) {
    const double rk = r[k];
    if (rk == 0.0) continue;
    const double* ak = a + static_cast<size_t>(k) * rows;
    for (int i = k + 1; i < rows; ++i) r[i] -= ak[i] * rk;
  }
}

// y := U^-1 y with U the leading pivots x pivots upper triangle of a.
template <int Rows = 0, int Pivots = 0>
void back_substitute(const double* a, int runtime_rows, int runtime_pivots, double* y) {
  const int rows = Rows > 0 ? Rows : runtime_rows;
  const int pivots = Pivots > 0 ? Pivots : runtime_pivots;
#pragma GCC unroll 16
  for (int k = pivots - 1; k >= 0; --k) {
    const double* ak = a + static_cast<size_t>(k) * rows;
    y[k] /= ak[k];
    const double yk = y[k];
    for (int i = 0; i < k; ++i) y[i] -= ak[i] * yk;
  }
}
using Forward = void (*)(const double* a, int rows, int pivots, const int* pivot_rows, double* r);
using Backward = void (*)(const double* a, int rows, int pivots, double* y);
// Rows and pivots of an interval (n NCOL, n (NCOL - 1)) and a coupling block (2n, n) at NCOL 4.
template <int N>
Forward fixed_forward(Block block) {
  return block == Block::interval ? &apply_elimination<N * kFixedNcol, N * (kFixedNcol - 1)> : &apply_elimination<2 * N, N>;
}
template <int N>
Backward fixed_backward(Block block) {
  return block == Block::interval ? &back_substitute<N * kFixedNcol, N * (kFixedNcol - 1)> : &back_substitute<2 * N, N>;
}
Forward forward_for(Block block, int n, int ncol) {
  switch (fixed_states(n, ncol)) {
    case 2: return fixed_forward<2>(block);
    case 5: return fixed_forward<5>(block);
    default: return &apply_elimination<>;
  }
}
Backward backward_for(Block block, int n, int ncol) {
  switch (fixed_states(n, ncol)) {
    case 2: return fixed_backward<2>(block);
    case 5: return fixed_backward<5>(block);
    default: return &back_substitute<>;
  }
}

// y := U^-T y: the multipliers that cancel a row's entries in the pivot columns.
void transposed_substitute(const double* a, int rows, int pivots, double* y) {
  for (int k = 0; k < pivots; ++k) {
    const double* ak = a + static_cast<size_t>(k) * rows;
    double s = y[k];
    for (int i = 0; i < k; ++i) s -= ak[i] * y[i];
    y[k] = s / ak[k];
  }
}

double dot(const double* x, const double* y, int count) {
  double s = 0.0;
  for (int i = 0; i < count; ++i) s += x[i] * y[i];
  return s;
}

class CondensationSolver final : public SparseLinearSolver {
 public:
  explicit CondensationSolver(const CollocationSystem& system)
      : system_(system), n_(system.state_dimension()), ncol_(system.mesh().ncol()), ntst_(system.mesh().ntst()),
        m_(n_ * ncol_), q_(n_ * (ncol_ - 1)), size_(system.size()) {
    if (ntst_ < 2) throw Error("condensation needs NTST >= 2");
  }

  std::string name() const override { return "condensation"; }
  bool factorised() const { return factorised_; }

  void analyze(const Eigen::SparseMatrix<double>& matrix) override {
    if (!system_.is_linearised_pattern(matrix))
      throw Error("condensation: the matrix is not a Jacobian assembled by its collocation system's linearise");
    bordered_ = matrix.rows() == size_ + 1;
    e_ = bordered_ ? 1 : 0;
    wcols_ = q_ + 2 * n_ + e_;
    gcols_ = 3 * n_ + e_;
    fixed_states_ = fixed_states(n_, ncol_);
    eliminate_interval_ = elimination_for(Block::interval, n_, ncol_, bordered_);
    eliminate_coupling_ = elimination_for(Block::coupling, n_, ncol_, bordered_);
    eliminate_final_ = elimination_for(Block::final, n_, ncol_, bordered_);
    forward_interval_ = forward_for(Block::interval, n_, ncol_);
    forward_coupling_ = forward_for(Block::coupling, n_, ncol_);
    backward_interval_ = backward_for(Block::interval, n_, ncol_);
    backward_coupling_ = backward_for(Block::coupling, n_, ncol_);
    interval_.assign(static_cast<size_t>(ntst_) * m_ * wcols_, 0.0);
    interval_pivots_.assign(static_cast<size_t>(ntst_) * q_, 0);
    coupling_.assign(static_cast<size_t>(ntst_) * 2 * n_ * gcols_, 0.0);
    coupling_pivots_.assign(static_cast<size_t>(ntst_) * n_, 0);
    interior_border_.assign(bordered_ ? static_cast<size_t>(ntst_) * q_ : 0, 0.0);
    point_border_.assign(bordered_ ? static_cast<size_t>(ntst_) * n_ : 0, 0.0);
    border_work_.assign(bordered_ ? static_cast<size_t>(ntst_) * n_ : 0, 0.0);
    border_left_.assign(bordered_ ? static_cast<size_t>(ntst_) * n_ : 0, 0.0);
    border_right_.assign(bordered_ ? static_cast<size_t>(ntst_) * n_ : 0, 0.0);
    border_parameter_.assign(bordered_ ? static_cast<size_t>(ntst_) : 0, 0.0);
    interval_failed_.assign(ntst_, 0);
    reduced_border_rhs_.assign(bordered_ ? static_cast<size_t>(ntst_) : 0, 0.0);
    reduced_work_.assign(n_ + e_, 0.0);
    // A chunk of intervals worth sending to another thread: about 2e4 flops of elimination.
    const double flops = static_cast<double>(m_) * wcols_ * std::max(q_, 1);
    min_chunk_ = std::max(1, static_cast<int>(2e4 / flops));
    final_.assign(static_cast<size_t>(n_ + e_) * (n_ + e_), 0.0);
    final_pivots_.assign(n_ + e_, 0);
    reduced_rhs_.resize(static_cast<size_t>(ntst_) * m_);
    coupling_rhs_.resize(static_cast<size_t>(ntst_) * 2 * n_);
    analysed_ = true;
    factorised_ = false;
  }

  void factorize(const Eigen::SparseMatrix<double>& matrix) override {
    if (!analysed_ || !system_.is_linearised_pattern(matrix) || (matrix.rows() == size_ + 1) != bordered_)
      analyze(matrix);
    factorised_ = false;
    const double* values = matrix.valuePtr();
    const int* outer = matrix.outerIndexPtr();
    const int n = n_, m = m_;
    const int first = n, next = 2 * n, lambda = 3 * n;  // column offsets in a coupling block
    // Border row entries on the mesh-point values, x_j = node (j, 0); accumulated as the
    // interior and the earlier mesh points are eliminated.
    double border_lambda = 0.0;
    if (bordered_) {
      for (int j = 0; j < ntst_; ++j)
        for (int k = 0; k < n; ++k) border_work_[j * n + k] = values[outer[n * j * ncol_ + k + 1] - 1];
      border_lambda = values[outer[size_ + 1] - 1];
    }
    // 1. Every interval on its own (in parallel with the system's executor): eliminate the
    //    interior, and keep what the border row loses by it; applied below in interval order.
    auto interval_step = [&](int, int begin, int end) {
      for (int j = begin; j < end; ++j)
        if (!with_sizes([&](auto sizes) { return eliminate_interval<decltype(sizes)::n, decltype(sizes)::ncol>(j, values, outer); })) {
          interval_failed_[j] = 1;
          return;  // later intervals of this chunk are not needed: the first failure is reported
        }
    };
    std::fill(interval_failed_.begin(), interval_failed_.end(), 0);
    if (const auto parallel = system_.executor())
      parallel->for_chunks(ntst_, interval_step, min_chunk_);
    else
      interval_step(0, 0, ntst_);
    for (int j = 0; j < ntst_; ++j)
      if (interval_failed_[j]) singular(j);
    for (int j = 0; j < ntst_; ++j) {
      double* w = interval_.data() + static_cast<size_t>(j) * m * wcols_;
      const int x_next = (j + 1 < ntst_) ? j + 1 : 0;  // the last interval's right end is x_0 (times B)
      if (bordered_) {
        for (int k = 0; k < n; ++k) {
          border_work_[j * n + k] -= border_left_[j * n + k];
          border_work_[x_next * n + k] -= border_right_[j * n + k];
        }
        border_lambda -= border_parameter_[j];
      }
      if (j == 0) continue;

      // 2. Eliminate x_j from the n rows left over so far and interval j's n.
      with_sizes([&](auto sizes) { eliminate_point<decltype(sizes)::n, decltype(sizes)::ncol>(j, x_next, w, border_lambda); });
    }

    // 3. The n rows left, on x_0 (their x_0 and x_NTST = x_0 columns summed) and lambda, with
    //    the border row below.
    const int f = n + e_;
    const double* last = coupling_.data() + static_cast<size_t>(ntst_ - 1) * 2 * n * gcols_;
    const int rows = 2 * n;
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i)
        final_[static_cast<size_t>(k) * f + i] = last[static_cast<size_t>(first + k) * rows + n + i] +
                                                 last[static_cast<size_t>(next + k) * rows + n + i];
    if (bordered_) {
      for (int i = 0; i < n; ++i) final_[static_cast<size_t>(n) * f + i] = last[static_cast<size_t>(lambda) * rows + n + i];
      for (int k = 0; k < n; ++k) final_[static_cast<size_t>(k) * f + n] = border_work_[k];
      final_[static_cast<size_t>(n) * f + n] = border_lambda;
    }
    if (eliminate_final_(final_.data(), f, f, f, final_pivots_.data()) >= 0)
      throw NumericalError("condensation: the matrix is singular (the reduced system in x_0" +
                           std::string(bordered_ ? " and the parameter" : "") + " has a zero pivot)");
    factorised_ = true;
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const override {
    Eigen::VectorXd x;
    solve_into(rhs, x);
    return x;
  }

  void solve_into(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) const override {
    if (!factorised_) throw Error("condensation solve: no factorisation");
    const int dim = size_ + e_;
    if (rhs.size() != dim) throw Error("condensation solve: the right-hand side has the wrong length");
    if (&rhs == &x) throw Error("condensation solve: the right-hand side and the solution must differ");
    x.resize(dim);
    with_sizes([&](auto sizes) { solve_sized<decltype(sizes)::n, decltype(sizes)::ncol>(rhs, x); });
  }

  // solve_into's work; N, NCOL > 0: the sizes fixed at compile time (fixed_states), the same operations.
  template <int N = 0, int NCOL = 0>
  void solve_sized(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) const {
    const int n = N > 0 ? N : n_, ncol = NCOL > 0 ? NCOL : ncol_;
    const int m = n * ncol, q = n * (ncol - 1), rows = 2 * n;
    const int left = q, right = q + n, parameter = q + 2 * n;
    const int first = n, next = 2 * n, lambda = 3 * n;
    const std::shared_ptr<const IntervalExecutor> parallel = system_.executor();
    double border_rhs = bordered_ ? rhs[size_] : 0.0;
    // Forward: the same eliminations on the right-hand side; the intervals' own first (in
    // parallel), then the mesh points' in order.
    auto forward = [&](int, int begin, int end) {
      for (int j = begin; j < end; ++j) {
        const double* w = interval_.data() + static_cast<size_t>(j) * m * wcols_;
        double* r = reduced_rhs_.data() + static_cast<size_t>(j) * m;
        std::copy(rhs.data() + j * m, rhs.data() + (j + 1) * m, r);
        forward_interval_(w, m, q, interval_pivots_.data() + static_cast<size_t>(j) * q, r);
        if (bordered_) reduced_border_rhs_[j] = dot(interior_border_.data() + static_cast<size_t>(j) * q, r, q);
      }
    };
    if (parallel)
      parallel->for_chunks(ntst_, forward, 4 * min_chunk_);
    else
      forward(0, 0, ntst_);
    for (int j = 0; j < ntst_; ++j) {
      const double* r = reduced_rhs_.data() + static_cast<size_t>(j) * m;
      if (bordered_) border_rhs -= reduced_border_rhs_[j];
      if (j == 0) continue;
      const double* g = coupling_.data() + static_cast<size_t>(j) * 2 * n * gcols_;
      double* c = coupling_rhs_.data() + static_cast<size_t>(j) * rows;
      const double* top = (j == 1) ? reduced_rhs_.data() + q : coupling_rhs_.data() + static_cast<size_t>(j - 1) * rows + n;
      std::copy(top, top + n, c);
      std::copy(r + q, r + m, c + n);
      forward_coupling_(g, rows, n, coupling_pivots_.data() + static_cast<size_t>(j) * n, c);
      if (bordered_) border_rhs -= dot(point_border_.data() + static_cast<size_t>(j) * n, c, n);
    }
    // The reduced system.
    const int f = n + e_;
    double* x0 = x.data();  // node (0, 0)
    const double* top = coupling_rhs_.data() + static_cast<size_t>(ntst_ - 1) * rows + n;
    double* reduced = reduced_work_.data();
    for (int i = 0; i < n; ++i) reduced[i] = top[i];
    if (bordered_) reduced[n] = border_rhs;
    apply_elimination(final_.data(), f, f, final_pivots_.data(), reduced);
    back_substitute(final_.data(), f, f, reduced);
    for (int i = 0; i < n; ++i) x0[i] = reduced[i];
    const double dlambda = bordered_ ? reduced[n] : 0.0;
    if (bordered_) x[size_] = dlambda;
    // Back: mesh points x_{NTST-1}, ..., x_1 from their pivot rows, then every interior.
    auto point = [&](int j) { return x.data() + static_cast<size_t>(n) * j * ncol; };
    for (int j = ntst_ - 1; j >= 1; --j) {
      const double* g = coupling_.data() + static_cast<size_t>(j) * 2 * n * gcols_;
      const double* c = coupling_rhs_.data() + static_cast<size_t>(j) * rows;
      const double* xn = point(j + 1 < ntst_ ? j + 1 : 0);
      double* xj = point(j);
      for (int i = 0; i < n; ++i) {
        double s = c[i];
        for (int k = 0; k < n; ++k)
          s -= g[static_cast<size_t>(first + k) * rows + i] * x0[k] + g[static_cast<size_t>(next + k) * rows + i] * xn[k];
        if (bordered_) s -= g[static_cast<size_t>(lambda) * rows + i] * dlambda;
        xj[i] = s;
      }
      backward_coupling_(g, rows, n, xj);
    }
    auto interiors = [&](int, int begin, int end) {
      for (int j = begin; j < end; ++j) {
        const double* w = interval_.data() + static_cast<size_t>(j) * m * wcols_;
        const double* r = reduced_rhs_.data() + static_cast<size_t>(j) * m;
        const double* xj = point(j);
        const double* xn = point(j + 1 < ntst_ ? j + 1 : 0);
        double* y = x.data() + static_cast<size_t>(n) * (j * ncol + 1);  // nodes (j, 1..ncol-1)
        for (int i = 0; i < q; ++i) y[i] = r[i];
        for (int k = 0; k < n; ++k) {
          const double* wl = w + static_cast<size_t>(left + k) * m;
          const double* wr = w + static_cast<size_t>(right + k) * m;
          const double a = xj[k], b = xn[k];
          for (int i = 0; i < q; ++i) y[i] -= wl[i] * a + wr[i] * b;
        }
        if (bordered_) {
          const double* wp = w + static_cast<size_t>(parameter) * m;
          for (int i = 0; i < q; ++i) y[i] -= wp[i] * dlambda;
        }
        backward_interval_(w, m, q, y);
      }
    };
    if (parallel)
      parallel->for_chunks(ntst_, interiors, 4 * min_chunk_);
    else
      interiors(0, 0, ntst_);
  }

  // The period map's Jacobian from the factors (see condensed_period_map in the header).
  Eigen::MatrixXd period_map() const {
    if (!factorised_) throw Error("condensation period map: no factorisation");
    const int n = n_, m = m_, q = q_;
    const int left = q, right = q + n;
    // After step 1, interval j's n leftover rows read E_j x_j + F_j x_{j+1} (+ lambda column):
    // x_{j+1} = -F_j^-1 E_j x_j on the linearised orbit at fixed lambda.
    std::vector<Eigen::MatrixXd> transition(ntst_);
    auto each = [&](int, int begin, int end) {
      // [F_j | E_j], n x 2n column-major: F_j eliminated with partial pivoting, E_j carried
      // along, then U^-1 on each column of E_j (the small-block routines of the factorisation).
      std::vector<double> a(static_cast<size_t>(2) * n * n);
      std::vector<int> pivots(n);
      for (int j = begin; j < end; ++j) {
        const double* w = interval_.data() + static_cast<size_t>(j) * m * wcols_;
        for (int k = 0; k < n; ++k)
          for (int i = 0; i < n; ++i) {
            a[static_cast<size_t>(k) * n + i] = w[static_cast<size_t>(right + k) * m + q + i];
            a[static_cast<size_t>(n + k) * n + i] = w[static_cast<size_t>(left + k) * m + q + i];
          }
        Eigen::MatrixXd& t = transition[j];  // -T_j = F_j^-1 E_j
        t.resize(n, n);
        if (eliminate(a.data(), n, 2 * n, n, pivots.data()) >= 0) {
          t.setConstant(std::numeric_limits<double>::quiet_NaN());  // F_j singular: no transition
          continue;
        }
        for (int k = 0; k < n; ++k) {
          double* column = a.data() + static_cast<size_t>(n + k) * n;
          back_substitute(a.data(), n, n, column);
          for (int i = 0; i < n; ++i) t(i, k) = column[i];
        }
      }
    };
    if (const auto parallel = system_.executor())
      parallel->for_chunks(ntst_, each, 4 * min_chunk_);
    else
      each(0, 0, ntst_);
    // The last interval's F was assembled times B (its right end is B x_0): the product is
    // B T_{NTST-1} ... T_0, the map CollocationSystem::period_map_jacobian defines.
    Eigen::MatrixXd product = Eigen::MatrixXd::Identity(n, n), next(n, n);
    for (int j = 0; j < ntst_; ++j) {
      next.noalias() = -transition[j] * product;
      product.swap(next);
    }
    return product;
  }

  // Step 2 of factorize for mesh point x_j, j >= 1 (w: interval j's eliminated block):
  // eliminate x_j from the n rows left over so far (top) and interval j's n (bottom), and the
  // border row's x_j entries. N, NCOL > 0: the sizes fixed at compile time, the same operations.
  template <int N = 0, int NCOL = 0>
  void eliminate_point(int j, int x_next, const double* w, double& border_lambda) {
    const int n = N > 0 ? N : n_, ncol = NCOL > 0 ? NCOL : ncol_;
    const int m = n * ncol, q = n * (ncol - 1);
    const int left = q, right = q + n, parameter = q + 2 * n;  // column offsets in an interval block
    const int cur = 0, first = n, next = 2 * n, lambda = 3 * n;  // ... and in a coupling block
    // Columns [x_j | x_0 | x_{j+1} | lambda], 2n rows.
    double* g = coupling_.data() + static_cast<size_t>(j) * 2 * n * gcols_;
    const int rows = 2 * n;
    auto put_top = [&](int column, const double* source) {  // the leftover rows
      for (int i = 0; i < n; ++i) g[static_cast<size_t>(column) * rows + i] = source[i];
    };
    if (j == 1) {
      const double* w0 = interval_.data();
      for (int k = 0; k < n; ++k) {
        put_top(cur + k, w0 + static_cast<size_t>(right + k) * m + q);
        put_top(first + k, w0 + static_cast<size_t>(left + k) * m + q);
      }
      if (bordered_) put_top(lambda, w0 + static_cast<size_t>(parameter) * m + q);
    } else {
      const double* previous = coupling_.data() + static_cast<size_t>(j - 1) * 2 * n * gcols_;
      for (int k = 0; k < n; ++k) {
        put_top(cur + k, previous + static_cast<size_t>(next + k) * rows + n);
        put_top(first + k, previous + static_cast<size_t>(first + k) * rows + n);
      }
      if (bordered_) put_top(lambda, previous + static_cast<size_t>(lambda) * rows + n);
    }
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i) {
        g[static_cast<size_t>(next + k) * rows + i] = 0.0;
        g[static_cast<size_t>(cur + k) * rows + n + i] = w[static_cast<size_t>(left + k) * m + q + i];
        g[static_cast<size_t>(first + k) * rows + n + i] = 0.0;
        g[static_cast<size_t>(next + k) * rows + n + i] = w[static_cast<size_t>(right + k) * m + q + i];
      }
    if (bordered_)
      for (int i = 0; i < n; ++i) g[static_cast<size_t>(lambda) * rows + n + i] = w[static_cast<size_t>(parameter) * m + q + i];
    int* cpivots = coupling_pivots_.data() + static_cast<size_t>(j) * n;
    if (eliminate_coupling_(g, rows, gcols_, n, cpivots) >= 0) singular(j);
    if (bordered_) {
      double* gamma = point_border_.data() + static_cast<size_t>(j) * n;
      std::copy(border_work_.begin() + j * n, border_work_.begin() + (j + 1) * n, gamma);
      transposed_substitute(g, rows, n, gamma);
      for (int k = 0; k < n; ++k) {
        border_work_[k] -= dot(gamma, g + static_cast<size_t>(first + k) * rows, n);
        border_work_[x_next * n + k] -= dot(gamma, g + static_cast<size_t>(next + k) * rows, n);
      }
      border_lambda -= dot(gamma, g + static_cast<size_t>(lambda) * rows, n);
    }
  }

  // Step 1 of factorize for interval j: copy its blocks, eliminate the interior, and the border
  // row's losses (border_left_, border_right_, border_parameter_). False: a zero pivot.
  // N, NCOL > 0: the sizes fixed at compile time (fixed_states), the same operations.
  template <int N = 0, int NCOL = 0>
  bool eliminate_interval(int j, const double* values, const int* outer) {
    const int n = N > 0 ? N : n_, ncol = NCOL > 0 ? NCOL : ncol_;
    const int m = n * ncol, q = n * (ncol - 1);
    const int left = q, right = q + n, parameter = q + 2 * n;
    // 1. Interval j: [interior | x_j | x_{j+1} | dr/dlambda], m rows; eliminate the interior.
    double* w = interval_.data() + static_cast<size_t>(j) * m * wcols_;
    for (int l = 0; l <= ncol; ++l) {
      const int column0 = l == 0 ? left : (l == ncol ? right : (l - 1) * n);
      for (int k = 0; k < n; ++k) {
        const double* source = values + system_.block_value_position(j, l, k, bordered_);
        std::copy(source, source + m, w + static_cast<size_t>(column0 + k) * m);
      }
    }
    if (bordered_) {
      const double* source = values + outer[size_] + j * m;
      std::copy(source, source + m, w + static_cast<size_t>(parameter) * m);
    }
    int* pivots = interval_pivots_.data() + static_cast<size_t>(j) * q;
    if (eliminate_interval_(w, m, wcols_, q, pivots) >= 0) return false;
    if (bordered_) {
      // The border row minus beta^T (pivot rows) has no interior entries left.
      double* beta = interior_border_.data() + static_cast<size_t>(j) * q;
      for (int l = 1; l < ncol; ++l)
        for (int k = 0; k < n; ++k) beta[(l - 1) * n + k] = values[outer[n * (j * ncol + l) + k + 1] - 1];
      transposed_substitute(w, m, q, beta);
      for (int k = 0; k < n; ++k) {
        border_left_[j * n + k] = dot(beta, w + static_cast<size_t>(left + k) * m, q);
        border_right_[j * n + k] = dot(beta, w + static_cast<size_t>(right + k) * m, q);
      }
      border_parameter_[j] = dot(beta, w + static_cast<size_t>(parameter) * m, q);
    }
    return true;
  }

 private:
  [[noreturn]] void singular(int interval) const {
    throw NumericalError("condensation: the matrix is singular (a zero pivot in mesh interval " +
                         std::to_string(interval) + ")");
  }

  const CollocationSystem& system_;
  const int n_, ncol_, ntst_, m_, q_, size_;
  bool analysed_ = false, factorised_ = false, bordered_ = false;
  int fixed_states_ = 0;  // fixed_states(n, ncol): n when the blocks' loops unroll at compile time, else 0
  // body(sizes) with sizes.n, sizes.ncol compile-time constants: (n, 4) for the fixed sizes, else
  // (0, 0), the run-time sizes.
  template <int N, int NCOL>
  struct Sizes {
    static constexpr int n = N, ncol = NCOL;
  };
  template <class Body>
  auto with_sizes(Body&& body) const -> decltype(body(Sizes<0, 0>{})) {
    switch (fixed_states_) {
      case 2: return body(Sizes<2, kFixedNcol>{});
      case 5: return body(Sizes<5, kFixedNcol>{});
      default: return body(Sizes<0, 0>{});
    }
  }
  int e_ = 0;       // 1 when bordered (the parameter column and border row)
  int wcols_ = 0;   // interval block: q interior + n left + n right + e parameter columns
  int gcols_ = 0;   // coupling block: n (x_j) + n (x_0) + n (x_{j+1}) + e (lambda) columns
  // The eliminations of the three kinds of block (elimination_for: fixed sizes where they fit).
  Elimination eliminate_interval_ = &eliminate, eliminate_coupling_ = &eliminate, eliminate_final_ = &eliminate;
  Forward forward_interval_ = &apply_elimination<>, forward_coupling_ = &apply_elimination<>;
  Backward backward_interval_ = &back_substitute<>, backward_coupling_ = &back_substitute<>;
  std::vector<double> interval_;        // NTST blocks m x wcols, eliminated
  std::vector<int> interval_pivots_;    // NTST x q
  std::vector<double> coupling_;        // NTST blocks 2n x gcols (block 0 unused), eliminated
  std::vector<int> coupling_pivots_;    // NTST x n
  std::vector<double> interior_border_; // NTST x q: U^-T (border row's interior entries)
  std::vector<double> point_border_;    // NTST x n: the same for x_j in step 2
  std::vector<double> border_work_;     // the border row's x_j entries during factorisation
  // What interval j's step 1 takes from the border row's x_j, x_{j+1} and lambda entries.
  std::vector<double> border_left_, border_right_, border_parameter_;
  std::vector<char> interval_failed_;
  int min_chunk_ = 1;
  mutable std::vector<double> reduced_border_rhs_;
  mutable std::vector<double> reduced_work_;  // n + e
  std::vector<double> final_;           // (n + e) x (n + e), eliminated
  std::vector<int> final_pivots_;
  mutable std::vector<double> reduced_rhs_, coupling_rhs_;
};

}  // namespace

std::unique_ptr<SparseLinearSolver> make_condensation_solver(const CollocationSystem& system) {
  if (system.mesh().ntst() < 2) return make_sparse_linear_solver("klu");
  return std::make_unique<CondensationSolver>(system);
}

bool condensed_period_map(const SparseLinearSolver& solver, Eigen::MatrixXd& map) {
  const auto* condensation = dynamic_cast<const CondensationSolver*>(&solver);
  if (!condensation || !condensation->factorised()) return false;
  map = condensation->period_map();
  return true;
}

const std::vector<std::string>& linear_solver_names() {
  static const std::vector<std::string> names{"condensation", "klu", "umfpack"};
  return names;
}

std::string linear_solver_name_problem(const std::string& name) {
  const auto& names = linear_solver_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return "";
  std::string known;
  for (const std::string& n : names) known.append(known.empty() ? "" : ", ").append(n);
  return "is one of " + known + ", not '" + name + "'";
}

std::unique_ptr<SparseLinearSolver> make_collocation_linear_solver(const std::string& name,
                                                                   const CollocationSystem& system) {
  if (name == "condensation") return make_condensation_solver(system);
  return make_sparse_linear_solver(name);
}

}  // namespace swimcont

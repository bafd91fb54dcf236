#include "core/collocation.hpp"

#include "core/condensation_solver.hpp"
#include "core/errors.hpp"
#include "core/thread_pool.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace swimcont {

Eigen::VectorXd winding_offset(const Model& model, const Eigen::VectorXi& winding) {
  const int n = model.state_dimension();
  Eigen::VectorXd offset = Eigen::VectorXd::Zero(n);
  if (winding.size() == 0) return offset;
  if (winding.size() != n)
    throw Error("a winding needs one entry per state of model '" + model.name() + "' (" + std::to_string(n) +
                "), got " + std::to_string(winding.size()));
  std::vector<bool> is_angle(static_cast<size_t>(n), false);
  for (const AngleState& a : model.angle_states()) {
    is_angle[static_cast<size_t>(a.state)] = true;
    offset[a.state] = winding[a.state] * a.period;
  }
  for (int i = 0; i < n; ++i)
    if (winding[i] != 0 && !is_angle[static_cast<size_t>(i)])
      throw Error("a winding in state '" + model.state_names()[static_cast<size_t>(i)] + "' of model '" +
                  model.name() + "', which is not an angle state");
  return offset;
}

Eigen::VectorXi winding_between(const Model& model, const Eigen::VectorXd& z_start, const Eigen::VectorXd& z_end) {
  Eigen::VectorXi k = Eigen::VectorXi::Zero(model.state_dimension());
  for (const AngleState& a : model.angle_states())
    k[a.state] = static_cast<int>(std::lround((z_end[a.state] - z_start[a.state]) / a.period));
  return k;
}

CollocationSystem::CollocationSystem(const Model& model, CollocationMesh mesh, OrbitSymmetry symmetry,
                                     const Eigen::VectorXi& winding)
    : model_(&model), mesh_(std::move(mesh)), symmetry_(symmetry) {
  n_ = model.state_dimension();
  parameter_count_ = model.parameter_count();
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  size_ = n_ * ntst * ncol;
  boundary_sign_ = Eigen::VectorXd::Ones(n_);
  if (symmetry_ == OrbitSymmetry::half_period) {
    if (!model.symmetry_sign())
      throw Error("model '" + model.name() + "' declares no symmetry: a half-period (symmetric) orbit is undefined");
    boundary_sign_ = *model.symmetry_sign();
    if (std::abs(mesh_.span() - 0.5) > 1e-14)
      throw Error("a half-period orbit needs a mesh on [0, 1/2] (got span " + std::to_string(mesh_.span()) + ")");
  } else if (std::abs(mesh_.span() - 1.0) > 1e-14) {
    throw Error("a full-period orbit needs a mesh on [0, 1] (got span " + std::to_string(mesh_.span()) + ")");
  }
  winding_ = winding.size() ? winding : Eigen::VectorXi::Zero(n_);
  boundary_offset_ = winding_offset(model, winding_);
  if (winding_.any() && symmetry_ == OrbitSymmetry::half_period)
    throw Error("a rotating orbit (nonzero winding) cannot be computed on half a period");

  // Inner-product weights: exact quadrature of the piecewise interpolant; the end node of
  // interval j is node 0 of interval j + 1 (for the last one, B z(0), and B is a signature).
  weights_ = Eigen::VectorXd::Zero(size_);
  const Eigen::VectorXd& w = mesh_.node_quadrature_weights();
  for (int j = 0; j < ntst; ++j) {
    const double h = mesh_.width(j);
    for (int l = 0; l < ncol; ++l) weights_.segment(n_ * (j * ncol + l), n_).array() += h * w[l];
    const int next = (j + 1 < ntst) ? j + 1 : 0;
    weights_.segment(n_ * next * ncol, n_).array() += h * w[ncol];
  }

  // The unbordered sparsity pattern: column of node (j, l), component k, has the n * ncol rows
  // of every interval whose equations use that node (dense n x n blocks; the model's f_z is
  // treated as dense). Node (j, 0) is used by interval j and, as its right end, by interval
  // j - 1 (interval ntst - 1 for j = 0; the same interval when ntst = 1).
  column_start_.assign(size_ + 1, 0);
  row_index_.clear();
  row_index_.reserve(static_cast<size_t>(size_) * n_ * (ncol + 1));
  const int block_rows = n_ * ncol;
  for (int j = 0; j < ntst; ++j) {
    for (int l = 0; l < ncol; ++l) {
      std::vector<int> intervals{j};
      if (l == 0 && ntst > 1) intervals.push_back(j == 0 ? ntst - 1 : j - 1);
      std::sort(intervals.begin(), intervals.end());
      for (int k = 0; k < n_; ++k) {
        const int col = n_ * (j * ncol + l) + k;
        for (int interval : intervals)
          for (int r = 0; r < block_rows; ++r) row_index_.push_back(interval * block_rows + r);
        column_start_[col + 1] = static_cast<int>(row_index_.size());
      }
    }
  }
  // Block positions: the rows of interval j start inside column col at the offset of its slot.
  value_positions_.assign(static_cast<size_t>(ntst) * (ncol + 1) * n_, 0);
  for (int j = 0; j < ntst; ++j) {
    for (int l = 0; l <= ncol; ++l) {
      const int node_interval = (l == ncol) ? (j + 1 < ntst ? j + 1 : 0) : j;
      const int node_l = (l == ncol) ? 0 : l;
      for (int k = 0; k < n_; ++k) {
        const int col = n_ * (node_interval * ncol + node_l) + k;
        const int first_row = j * block_rows;
        const auto begin = row_index_.begin() + column_start_[col];
        const auto end = row_index_.begin() + column_start_[col + 1];
        const auto it = std::lower_bound(begin, end, first_row);
        value_positions_[(j * (ncol + 1) + l) * n_ + k] = static_cast<int>(it - row_index_.begin());
      }
    }
  }

  workspace(0);
}

CollocationSystem::Workspace& CollocationSystem::workspace(int worker) const {
  if (static_cast<int>(workspaces_.size()) <= worker) workspaces_.resize(worker + 1);
  Workspace& w = workspaces_[worker];
  if (w.z.size() != n_) {
    w.z.resize(n_);
    w.dz.resize(n_);
    w.f.resize(n_);
    w.ft.resize(n_);
    w.wrapped.resize(n_);
    w.fz.resize(n_, n_);
    w.fp.resize(n_, parameter_count_);
    w.fp_column.resize(n_);
    w.block_start.resize(static_cast<size_t>(kMaxNodes) * n_);
  }
  return w;
}

void CollocationSystem::set_executor(const std::shared_ptr<const IntervalExecutor>& executor) const {
  executor_ = executor;
  // Size every worker's workspace now, so that the parallel sections only read the vector.
  if (executor) workspace(executor->threads() - 1);
}

std::shared_ptr<const IntervalExecutor> CollocationSystem::executor() const {
  std::shared_ptr<const IntervalExecutor> e = executor_.lock();
  if (!e || e->threads() < 2 || &e->base_model() != model_) return nullptr;
  return e;
}

const double* CollocationSystem::node_pointer(const double* u, int j, int l, double* wrapped) const {
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  if (l < ncol) return u + n_ * (j * ncol + l);
  if (j + 1 < ntst) return u + n_ * (j + 1) * ncol;
  for (int i = 0; i < n_; ++i) wrapped[i] = boundary_sign_[i] * u[i] + boundary_offset_[i];
  return wrapped;
}

void CollocationSystem::residual(const Eigen::VectorXd& u, const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
  if (u.size() != size_) throw Error("collocation residual: u has the wrong length");
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  const double period = model_->period(p);
  const Eigen::MatrixXd& L = mesh_.basis_at_gauss();
  const Eigen::MatrixXd& D = mesh_.derivative_at_gauss();
  const Eigen::VectorXd& gauss = mesh_.gauss_points();
  r.resize(size_);
  Workspace& w = workspace(0);
  for (int j = 0; j < ntst; ++j) {
    const double h = mesh_.width(j), s0 = mesh_.points()[j];
    for (int c = 0; c < ncol; ++c) {
      w.z.setZero();
      w.dz.setZero();
      for (int l = 0; l <= ncol; ++l) {
        Eigen::Map<const Eigen::VectorXd> node(node_pointer(u.data(), j, l, w.wrapped.data()), n_);
        w.z.noalias() += L(c, l) * node;
        w.dz.noalias() += D(c, l) * node;
      }
      const double s = s0 + h * gauss[c];
      model_->rhs(period * s, w.z.data(), p.data(), w.f.data());
      r.segment(n_ * (j * ncol + c), n_) = w.dz - (h * period) * w.f;
    }
  }
}

bool CollocationSystem::has_pattern(bool bordered, const Eigen::SparseMatrix<double>& matrix) const {
  const int dim = bordered ? size_ + 1 : size_;
  const long nnz = static_cast<long>(column_start_.back()) + (bordered ? 2L * size_ + 1 : 0L);
  if (matrix.rows() != dim || matrix.cols() != dim || !matrix.isCompressed() || matrix.nonZeros() != nnz) return false;
  // A cheap spot check of the column starts (the full pattern is this system's by construction).
  const int* outer = matrix.outerIndexPtr();
  const int shift = bordered ? 1 : 0;
  return outer[1] == column_start_[1] + shift && outer[size_] == column_start_[size_] + shift * size_;
}

bool CollocationSystem::is_linearised_pattern(const Eigen::SparseMatrix<double>& matrix) const {
  return has_pattern(matrix.rows() == size_ + 1, matrix);
}

void CollocationSystem::build_pattern(bool bordered, Eigen::SparseMatrix<double>& matrix) const {
  const int dim = bordered ? size_ + 1 : size_;
  const int nnz = column_start_.back() + (bordered ? 2 * size_ + 1 : 0);
  matrix.resize(dim, dim);
  matrix.resizeNonZeros(nnz);
  int* outer = matrix.outerIndexPtr();
  int* inner = matrix.innerIndexPtr();
  int pos = 0;
  for (int col = 0; col < size_; ++col) {
    outer[col] = pos;
    for (int q = column_start_[col]; q < column_start_[col + 1]; ++q) inner[pos++] = row_index_[q];
    if (bordered) inner[pos++] = size_;
  }
  if (bordered) {
    outer[size_] = pos;
    for (int row = 0; row <= size_; ++row) inner[pos++] = row;
  }
  outer[dim] = pos;
  std::fill(matrix.valuePtr(), matrix.valuePtr() + nnz, 0.0);
}

template <int N, int NCOL>
void CollocationSystem::linearise_interval(int j, int worker, const Model& model, const LineariseTask& task) const {
  const int n = N > 0 ? N : n_;
  const int ntst = mesh_.ntst(), ncol = NCOL > 0 ? NCOL : mesh_.ncol();
  const double* L = mesh_.basis_at_gauss().data();  // column-major ncol x (ncol + 1): L(c, l) = L[c + l ncol]
  const double* D = mesh_.derivative_at_gauss().data();
  const double* gauss = mesh_.gauss_points().data();
  Workspace& w = workspaces_[worker];
  // Few states: the point's values on the stack, where the compiler keeps them in registers.
  constexpr int kLocal = N > 0 ? N : 1;
  double z_local[kLocal], dz_local[kLocal], f_local[kLocal], ft_local[kLocal], fp_local[kLocal],
      fz_local[kLocal * kLocal];
  double* z = N > 0 ? z_local : w.z.data();
  double* dz = N > 0 ? dz_local : w.dz.data();
  double* f = N > 0 ? f_local : w.f.data();
  double* ft = N > 0 ? ft_local : w.ft.data();
  double* fp = N > 0 ? fp_local : w.fp_column.data();
  double* fz = N > 0 ? fz_local : w.fz.data();
  const double h = mesh_.width(j), s0 = mesh_.points()[j];
  const double scale = h * task.period;
  const bool last = j + 1 == ntst;
  const double* node[kMaxNodes];  // the interval's ncol + 1 node values
  for (int l = 0; l <= ncol; ++l) node[l] = node_pointer(task.u, j, l, w.wrapped.data());
  // Where block (l, k)'s column of ncol n rows starts in the values (its Gauss point c, component i
  // at + c n + i); in the bordered matrix every column before it holds one more entry (the border row).
  int* starts = w.block_start.data();
  for (int l = 0; l <= ncol; ++l) {
    const int column0 = (l == ncol) ? n * ((last ? 0 : j + 1) * ncol) : n * (j * ncol + l);
    const int* position = value_positions_.data() + (j * (ncol + 1) + l) * n;
    for (int k = 0; k < n; ++k) starts[l * n + k] = position[k] + (task.bordered ? column0 + k : 0);
  }
  for (int c = 0; c < ncol; ++c) {
    for (int i = 0; i < n; ++i) z[i] = dz[i] = 0.0;
    for (int l = 0; l <= ncol; ++l) {
      const double lc = L[c + l * ncol], dc = D[c + l * ncol];
      const double* x = node[l];
      for (int i = 0; i < n; ++i) {
        z[i] += lc * x[i];
        dz[i] += dc * x[i];
      }
    }
    const double s = s0 + h * gauss[c];
    const double t = task.period * s;
    const int row0 = n * (j * ncol + c);
    // One plugin call for f, f_z and, when bordered, the free parameter's column of f_p
    // (and f_t for omega).
    model.evaluate(t, z, task.p, f, fz, task.free_parameter, task.bordered ? fp : nullptr,
                   task.omega_free ? ft : nullptr);
    for (int i = 0; i < n; ++i) task.residual[row0 + i] = dz[i] - scale * f[i];

    // Block (c, l) = D(c, l) I - h T L(c, l) f_z, times B for the wrapped end node (docs/theory.md
    // section 2). 0.0 - b f_ik off the diagonal, as the identity's zero minus the product (the
    // same bits as before, a zero's sign included).
    for (int l = 0; l <= ncol; ++l) {
      const bool wraps = l == ncol && last;
      const double d = D[c + l * ncol], b = scale * L[c + l * ncol];
      const int* start = starts + l * n;
      if (task.summed) {
        for (int k = 0; k < n; ++k) {
          double* v = task.values + start[k] + c * n;
          const double* fzk = fz + static_cast<size_t>(k) * n;
          const double sign = wraps ? boundary_sign_[k] : 1.0;
          for (int i = 0; i < n; ++i) v[i] += sign * ((i == k ? d : 0.0) - b * fzk[i]);
        }
      } else if (wraps) {
        for (int k = 0; k < n; ++k) {
          double* v = task.values + start[k] + c * n;
          const double* fzk = fz + static_cast<size_t>(k) * n;
          const double sign = boundary_sign_[k];
          for (int i = 0; i < n; ++i) v[i] = sign * ((i == k ? d : 0.0) - b * fzk[i]);
        }
      } else {
#pragma GCC unroll 8
        for (int k = 0; k < n; ++k) {
          double* v = task.values + start[k] + c * n;
          const double* fzk = fz + static_cast<size_t>(k) * n;
#pragma GCC unroll 8
          for (int i = 0; i < n; ++i) v[i] = (i == k ? d : 0.0) - b * fzk[i];
        }
      }
    }

    if (task.bordered) {
      // dr/dp_k at fixed s. For omega: T = 2 pi / omega and t = T s move too (dT/domega = -T/omega).
      double* column = task.border_column + row0;
      if (task.omega_free) {
        for (int i = 0; i < n; ++i) column[i] = scale / task.omega * (f[i] + t * ft[i]) - scale * fp[i];
      } else {
        for (int i = 0; i < n; ++i) column[i] = -scale * fp[i];
      }
    }
  }
}

void CollocationSystem::linearise_intervals(int begin, int end, int worker, const Model& model,
                                            const LineariseTask& task) const {
  // The paper's swimmers (three links: n = 2; six links: n = 5) at the examples' NCOL: every loop's
  // length fixed at compile time.
  if (n_ == 2 && mesh_.ncol() == 4) {
    for (int j = begin; j < end; ++j) linearise_interval<2, 4>(j, worker, model, task);
    return;
  }
  if (n_ == 5 && mesh_.ncol() == 4) {
    for (int j = begin; j < end; ++j) linearise_interval<5, 4>(j, worker, model, task);
    return;
  }
  switch (n_) {
    case 1: for (int j = begin; j < end; ++j) linearise_interval<1>(j, worker, model, task); return;
    case 2: for (int j = begin; j < end; ++j) linearise_interval<2>(j, worker, model, task); return;
    case 3: for (int j = begin; j < end; ++j) linearise_interval<3>(j, worker, model, task); return;
    case 4: for (int j = begin; j < end; ++j) linearise_interval<4>(j, worker, model, task); return;
    case 5: for (int j = begin; j < end; ++j) linearise_interval<5>(j, worker, model, task); return;
    default: for (int j = begin; j < end; ++j) linearise_interval<0>(j, worker, model, task); return;
  }
}

void CollocationSystem::linearise(const Eigen::VectorXd& u, const Eigen::VectorXd& p, int free_parameter,
                                  const Eigen::VectorXd* border_row, Eigen::SparseMatrix<double>& jacobian,
                                  Eigen::VectorXd& residual) const {
  if (u.size() != size_) throw Error("collocation linearise: u has the wrong length");
  const bool bordered = free_parameter >= 0;
  if (bordered && free_parameter >= parameter_count_)
    throw Error("collocation linearise: free parameter index out of range");
  if (bordered && border_row && border_row->size() != size_ + 1)
    throw Error("collocation linearise: the border row must have length size + 1");
  if (!has_pattern(bordered, jacobian)) build_pattern(bordered, jacobian);
  double* values = jacobian.valuePtr();
  // With two or more intervals every entry of the pattern belongs to exactly one block (or to
  // the border) and is written once below; with one interval two blocks share positions and
  // are summed, so the values are zeroed first.
  const int ntst = mesh_.ntst();
  const bool summed = ntst < 2;
  if (summed) std::fill(values, values + jacobian.nonZeros(), 0.0);

  residual.resize(size_);
  const int omega_index = model_->frequency_parameter();
  const LineariseTask task{u.data(), p.data(), free_parameter, bordered, summed, bordered && free_parameter == omega_index,
                           model_->period(p), p[omega_index], values,
                           bordered ? values + jacobian.outerIndexPtr()[size_] : nullptr, residual.data()};
  // Intervals are independent (each writes its own blocks, residual rows and border column rows):
  // in parallel when an executor is set, except with one interval (summed blocks).
  const std::shared_ptr<const IntervalExecutor> parallel = summed ? nullptr : executor();
  if (parallel) {
    parallel->for_chunks(ntst, [&](int worker, int begin, int end) {
      linearise_intervals(begin, end, worker, parallel->model(worker), task);
    });
  } else {
    linearise_intervals(0, ntst, 0, *model_, task);
  }

  if (bordered) {
    const int* outer = jacobian.outerIndexPtr();
    // Row `size` is the last entry of each column.
    for (int col = 0; col <= size_; ++col) values[outer[col + 1] - 1] = border_row ? (*border_row)[col] : 0.0;
  }
}

Eigen::MatrixXd CollocationSystem::parameter_derivatives(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const {
  if (u.size() != size_) throw Error("collocation parameter_derivatives: u has the wrong length");
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  const int omega_index = model_->frequency_parameter();
  const double omega = p[omega_index];
  const double period = model_->period(p);
  const Eigen::MatrixXd& L = mesh_.basis_at_gauss();
  const Eigen::VectorXd& gauss = mesh_.gauss_points();
  Eigen::MatrixXd result(size_, parameter_count_);
  Workspace& w = workspace(0);
  for (int j = 0; j < ntst; ++j) {
    const double h = mesh_.width(j), s0 = mesh_.points()[j];
    const double scale = h * period;
    for (int c = 0; c < ncol; ++c) {
      w.z.setZero();
      for (int l = 0; l <= ncol; ++l)
        w.z.noalias() += L(c, l) * Eigen::Map<const Eigen::VectorXd>(node_pointer(u.data(), j, l, w.wrapped.data()), n_);
      const double t = period * (s0 + h * gauss[c]);
      const int row0 = n_ * (j * ncol + c);
      model_->evaluate(t, w.z.data(), p.data(), w.f.data(), nullptr, w.fp.data(), w.ft.data());
      result.middleRows(row0, n_) = -scale * w.fp;
      result.block(row0, omega_index, n_, 1) += scale / omega * (w.f + t * w.ft);
    }
  }
  return result;
}

Eigen::MatrixXd CollocationSystem::condense(const std::function<void(int, int, Eigen::MatrixXd&, Eigen::MatrixXd&)>& blocks) const {
  const int ntst = mesh_.ntst(), m = n_ * mesh_.ncol();
  // Linearised equations of interval j: A_left dz_{j,0} + A_right (dz_{j,1}, ..., dz_{j,ncol}) = 0.
  // Eliminating the interior nodes leaves dz_{j,ncol} = T_j dz_{j,0} (docs/theory.md section 2); the
  // right end here is z itself at the interval end (the identification with B z(0) is not used).
  // The eliminations are independent per interval (in parallel with an executor); the product
  // is formed afterwards in interval order.
  std::vector<Eigen::MatrixXd> transition(ntst);  // -T_j
  auto eliminate = [&](int worker, int begin, int end) {
    Eigen::MatrixXd a_left(m, n_), a_right(m, m), eliminated(m, n_);
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
    for (int j = begin; j < end; ++j) {
      blocks(j, worker, a_left, a_right);
      lu.compute(a_right);
      eliminated = lu.solve(a_left);
      transition[j] = eliminated.bottomRows(n_);
    }
  };
  if (const auto parallel = executor())
    parallel->for_chunks(ntst, eliminate);
  else
    eliminate(0, 0, ntst);
  Eigen::MatrixXd next(n_, n_);
  Eigen::MatrixXd product = Eigen::MatrixXd::Identity(n_, n_);
  for (int j = 0; j < ntst; ++j) {
    next.noalias() = -transition[j] * product;  // T_j times the product so far
    product.swap(next);
  }
  if (symmetry_ == OrbitSymmetry::half_period) product = boundary_sign_.asDiagonal() * product;
  return product;
}

Eigen::MatrixXd CollocationSystem::period_map_jacobian(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const {
  if (u.size() != size_) throw Error("collocation period_map_jacobian: u has the wrong length");
  const int ncol = mesh_.ncol();
  const double period = model_->period(p);
  const Eigen::MatrixXd& L = mesh_.basis_at_gauss();
  const Eigen::MatrixXd& D = mesh_.derivative_at_gauss();
  const Eigen::VectorXd& gauss = mesh_.gauss_points();
  const std::shared_ptr<const IntervalExecutor> parallel = executor();
  return condense([&](int j, int worker, Eigen::MatrixXd& a_left, Eigen::MatrixXd& a_right) {
    const double h = mesh_.width(j), s0 = mesh_.points()[j];
    const double scale = h * period;
    Workspace& w = workspaces_[worker];
    const Model& model = parallel ? parallel->model(worker) : *model_;
    for (int c = 0; c < ncol; ++c) {
      w.z.setZero();
      for (int l = 0; l <= ncol; ++l)
        w.z.noalias() += L(c, l) * Eigen::Map<const Eigen::VectorXd>(node_pointer(u.data(), j, l, w.wrapped.data()), n_);
      const double t = period * (s0 + h * gauss[c]);
      model.jacobian_state(t, w.z.data(), p.data(), w.fz.data());
      for (int l = 0; l <= ncol; ++l) {
        Eigen::Block<Eigen::MatrixXd> block =
            l == 0 ? a_left.block(c * n_, 0, n_, n_) : a_right.block(c * n_, (l - 1) * n_, n_, n_);
        block = -scale * L(c, l) * w.fz;
        block.diagonal().array() += D(c, l);
      }
    }
  });
}

Eigen::MatrixXd CollocationSystem::period_map_jacobian(const Eigen::SparseMatrix<double>& jacobian) const {
  if (mesh_.ntst() < 2) throw Error("period_map_jacobian from a Jacobian needs NTST >= 2");
  const bool bordered = jacobian.rows() == size_ + 1;
  if (!has_pattern(bordered, jacobian))
    throw Error("period_map_jacobian: the matrix is not a Jacobian assembled by this system's linearise");
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  const double* values = jacobian.valuePtr();
  return condense([&](int j, int, Eigen::MatrixXd& a_left, Eigen::MatrixXd& a_right) {
    for (int l = 0; l <= ncol; ++l) {
      const bool wraps = (l == ncol && j + 1 == ntst);
      for (int k = 0; k < n_; ++k) {
        const int col = (l == ncol) ? n_ * ((j + 1 < ntst ? j + 1 : 0) * ncol) + k : n_ * (j * ncol + l) + k;
        const int base = value_positions_[(j * (ncol + 1) + l) * n_ + k] + (bordered ? col : 0);
        // The wrapped end node's block was stored times B (a signature: B^2 = I).
        const double sign = wraps ? boundary_sign_[k] : 1.0;
        for (int c = 0; c < ncol; ++c)
          for (int i = 0; i < n_; ++i) {
            const double v = sign * values[base + c * n_ + i];
            if (l == 0)
              a_left(c * n_ + i, k) = v;
            else
              a_right(c * n_ + i, (l - 1) * n_ + k) = v;
          }
      }
    }
  });
}

namespace {
// s reduced to [0, 1) by periodicity (laps: the whole periods removed, for the winding), and for
// half_period to [0, 1/2) with a flag for the image half.
double reduce_time(double s, double span, bool& image, double& laps) {
  laps = std::floor(s);
  double r = s - laps;
  image = false;
  if (span < 1.0 && r >= span) {
    r -= span;
    image = true;
  }
  return r;
}
}  // namespace

// sum_l weight_l z_{j,l} for a node weighting (basis values or derivatives) of interval j, into
// z (n values); the last interval's right end is B z(0), applied without a copy.
void CollocationSystem::combine_nodes(const Eigen::VectorXd& u, int j, const double* weight, double* z) const {
  const int ncol = mesh_.ncol(), ntst = mesh_.ntst();
  for (int i = 0; i < n_; ++i) z[i] = 0.0;
  for (int l = 0; l <= ncol; ++l) {
    const double w = weight[l];
    if (l == ncol && j + 1 == ntst) {
      for (int i = 0; i < n_; ++i) z[i] += w * (boundary_sign_[i] * u[i] + boundary_offset_[i]);
      continue;
    }
    const double* node = u.data() + n_ * (l == ncol ? (j + 1) * ncol : j * ncol + l);
    for (int i = 0; i < n_; ++i) z[i] += w * node[i];
  }
}

Eigen::VectorXd CollocationSystem::evaluate(const Eigen::VectorXd& u, double s) const {
  Eigen::VectorXd z(n_);
  evaluate(u, s, z.data());
  return z;
}

void CollocationSystem::evaluate(const Eigen::VectorXd& u, double s, double* z) const {
  if (u.size() != size_) throw Error("collocation evaluate: u has the wrong length");
  bool image = false;
  double laps = 0.0;
  const double r = reduce_time(s, mesh_.span(), image, laps);
  double sigma = 0.0;
  const int j = mesh_.locate(r, sigma);
  double b[kMaxNodes];
  mesh_.basis(sigma, b);
  combine_nodes(u, j, b, z);
  if (image)
    for (int i = 0; i < n_; ++i) z[i] *= boundary_sign_[i];
  if (laps != 0.0)  // zero on a half-period orbit
    for (int i = 0; i < n_; ++i) z[i] += laps * boundary_offset_[i];
}

Eigen::VectorXd CollocationSystem::evaluate_derivative(const Eigen::VectorXd& u, double s) const {
  if (u.size() != size_) throw Error("collocation evaluate_derivative: u has the wrong length");
  bool image = false;
  double laps = 0.0;
  const double r = reduce_time(s, mesh_.span(), image, laps);
  double sigma = 0.0;
  const int j = mesh_.locate(r, sigma);
  double b[kMaxNodes];
  mesh_.basis_derivative(sigma, b);
  const double h = mesh_.width(j);
  for (int l = 0; l <= mesh_.ncol(); ++l) b[l] /= h;
  Eigen::VectorXd z(n_);
  combine_nodes(u, j, b, z.data());
  if (image) z.array() *= boundary_sign_.array();
  return z;
}

Eigen::VectorXd CollocationSystem::discretise(const std::function<Eigen::VectorXd(double)>& z_of_s) const {
  Eigen::VectorXd u(size_);
  const std::vector<double> times = node_times();
  for (size_t q = 0; q < times.size(); ++q) {
    const Eigen::VectorXd z = z_of_s(times[q]);
    if (z.size() != n_) throw Error("collocation discretise: the function returns a vector of the wrong length");
    u.segment(n_ * static_cast<int>(q), n_) = z;
  }
  return u;
}

Eigen::VectorXd CollocationSystem::transfer(const Eigen::VectorXd& u, const CollocationSystem& target) const {
  if (target.state_dimension() != n_) throw Error("collocation transfer: the state dimensions differ");
  return target.discretise([&](double s) { return evaluate(u, s); });
}

std::vector<double> CollocationSystem::node_times() const {
  const int ntst = mesh_.ntst(), ncol = mesh_.ncol();
  std::vector<double> times;
  times.reserve(static_cast<size_t>(ntst) * ncol);
  for (int j = 0; j < ntst; ++j)
    for (int l = 0; l < ncol; ++l) times.push_back(mesh_.points()[j] + mesh_.width(j) * mesh_.nodes()[l]);
  return times;
}

double distance_modulo_angles(const CollocationSystem& a, const Eigen::VectorXd& ua, const CollocationSystem& b,
                              const Eigen::VectorXd& ub, int samples) {
  if (&a.model() != &b.model() && a.model().name() != b.model().name())
    throw Error("distance_modulo_angles: orbits of two different models");
  const int n = a.state_dimension();
  if (b.state_dimension() != n || samples < 1) throw Error("distance_modulo_angles: the orbits do not match");
  Eigen::MatrixXd difference(n, samples);
  for (int q = 0; q < samples; ++q) {
    const double s = static_cast<double>(q) / samples;
    difference.col(q) = a.evaluate(ua, s) - b.evaluate(ub, s);
  }
  const Eigen::VectorXd mean = difference.rowwise().mean();
  for (const AngleState& angle : a.model().angle_states())
    difference.row(angle.state).array() -= std::round(mean[angle.state] / angle.period) * angle.period;
  return difference.cwiseAbs().maxCoeff();
}

MeshErrorEstimate estimate_mesh_error(const CollocationSystem& system, const Eigen::VectorXd& u) {
  const CollocationMesh& mesh = system.mesh();
  const int old_ntst = mesh.ntst(), ncol = mesh.ncol(), n = system.state_dimension();
  if (u.size() != system.size()) throw Error("estimate_mesh_error: u has the wrong length");
  // d^ncol/dsigma^ncol of the Lagrange polynomial of node l: ncol! / prod_{m != l} (x_l - x_m).
  const Eigen::VectorXd& x = mesh.nodes();
  Eigen::VectorXd coefficient(ncol + 1);
  double factorial = 1.0;
  for (int k = 2; k <= ncol; ++k) factorial *= k;
  for (int l = 0; l <= ncol; ++l) {
    double prod = 1.0;
    for (int m = 0; m <= ncol; ++m)
      if (m != l) prod *= x[l] - x[m];
    coefficient[l] = factorial / prod;
  }
  const Eigen::VectorXd sign = system.symmetry() == OrbitSymmetry::half_period ? *system.model().symmetry_sign()
                                                                               : Eigen::VectorXd::Ones(n);
  auto node = [&](int j, int l) -> Eigen::VectorXd {
    if (l < ncol) return u.segment(n * (j * ncol + l), n);
    if (j + 1 < old_ntst) return u.segment(n * (j + 1) * ncol, n);
    return Eigen::VectorXd(sign.cwiseProduct(u.head(n)) + system.boundary_offset());
  };
  // The NCOL-th derivative in s, constant on each interval.
  Eigen::MatrixXd derivative(n, old_ntst);
  for (int j = 0; j < old_ntst; ++j) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    for (int l = 0; l <= ncol; ++l) d += coefficient[l] * node(j, l);
    derivative.col(j) = d / std::pow(mesh.width(j), ncol);
  }
  // Jump at the right end of interval j, divided by the distance of the interval midpoints:
  // an estimate of z^(ncol+1) there. Past the span the orbit continues as B z (s - span).
  Eigen::VectorXd jump(old_ntst);
  for (int j = 0; j < old_ntst; ++j) {
    const bool last = (j + 1 == old_ntst);
    const Eigen::VectorXd next = last ? Eigen::VectorXd(sign.cwiseProduct(derivative.col(0))) : Eigen::VectorXd(derivative.col(j + 1));
    const double next_width = mesh.width(last ? 0 : j + 1);
    jump[j] = (next - derivative.col(j)).norm() / (0.5 * (mesh.width(j) + next_width));
  }
  // Estimate per interval from the jumps at its two ends, smoothed once with weights
  // (1/4, 1/2, 1/4) over the neighbours (periodically). The derivative of the collocation
  // polynomial is only O(h) accurate, the same order as the jump it feeds, so on a mesh that
  // is already non-uniform the raw estimate is noisy; without the smoothing, repeated
  // adaptation drifts to worse meshes (measured on strongly forced Duffing orbits: one
  // smoothing pass keeps the error after 1..8 passes at 5-10x below the uniform mesh's).
  MeshErrorEstimate out;
  Eigen::VectorXd raw(old_ntst), &density = out.density;
  density.resize(old_ntst);
  out.interval_error.resize(old_ntst);
  auto wrap = [&](int j) { return (j + old_ntst) % old_ntst; };
  for (int j = 0; j < old_ntst; ++j) raw[j] = 0.5 * (jump[wrap(j - 1)] + jump[j]);
  for (int j = 0; j < old_ntst; ++j) {
    const double smoothed = 0.25 * raw[wrap(j - 1)] + 0.5 * raw[j] + 0.25 * raw[wrap(j + 1)];
    density[j] = std::pow(smoothed, 1.0 / (ncol + 1));
    out.interval_error[j] = smoothed * std::pow(mesh.width(j), ncol + 1);
  }
  // The interpolation error constant of NCOL Gauss nodes: max |prod (sigma - c_i)| / (NCOL+1)!
  // = NCOL!^2 / ((2 NCOL)! (NCOL+1)!) (shifted Legendre polynomial).
  double constant = 1.0;
  for (int k = 1; k <= ncol; ++k) constant *= static_cast<double>(k) / ((ncol + k) * (k + 1.0));
  double scale = 0.0;
  for (int j = 0; j < old_ntst; ++j) scale = std::max(scale, u.segment(n * j * ncol, n).cwiseAbs().maxCoeff());
  out.error = constant * out.interval_error.maxCoeff();
  out.relative_error = out.error / std::max(scale, 1.0);
  // On a mesh that equidistributes the estimate every h_j density_j equals (integral of the
  // density) / NTST: the ratio of the largest interval's error to that mesh's.
  double integral = 0.0;
  for (int j = 0; j < old_ntst; ++j) integral += density[j] * mesh.width(j);
  const double equidistributed = std::pow(integral / old_ntst, ncol + 1);
  out.nonuniformity = equidistributed > 0.0 ? out.interval_error.maxCoeff() / equidistributed : 1.0;
  return out;
}

CollocationMesh adapt_mesh(const CollocationSystem& system, const Eigen::VectorXd& u, int ntst) {
  if (ntst < 1) throw Error("adapt_mesh: NTST must be at least 1");
  if (u.size() != system.size()) throw Error("adapt_mesh: u has the wrong length");
  const CollocationMesh& mesh = system.mesh();
  const int old_ntst = mesh.ntst(), ncol = mesh.ncol();
  const Eigen::VectorXd density = estimate_mesh_error(system, u).density;
  const double span = mesh.span();
  double mean = 0.0;
  for (int j = 0; j < old_ntst; ++j) mean += density[j] * mesh.width(j);
  mean /= span;
  if (!(mean > 0.0) || !std::isfinite(mean)) return CollocationMesh(ntst, ncol, span);
  // A floor keeps intervals where the estimate vanishes (by chance) from growing without bound.
  const double floor = 1e-3 * mean;
  std::vector<double> cumulative(old_ntst + 1, 0.0);
  for (int j = 0; j < old_ntst; ++j) cumulative[j + 1] = cumulative[j] + mesh.width(j) * std::max(density[j], floor);
  const double total = cumulative.back();
  std::vector<double> points(ntst + 1);
  points[0] = 0.0;
  points[ntst] = span;
  int j = 0;
  for (int k = 1; k < ntst; ++k) {
    const double target = total * k / ntst;
    while (j + 1 < old_ntst && cumulative[j + 1] < target) ++j;
    const double fraction = (target - cumulative[j]) / (cumulative[j + 1] - cumulative[j]);
    points[k] = mesh.points()[j] + mesh.width(j) * std::clamp(fraction, 0.0, 1.0);
  }
  for (int k = 1; k <= ntst; ++k)
    if (!(points[k] > points[k - 1])) return CollocationMesh(ntst, ncol, span);  // degenerate estimate
  return CollocationMesh(std::move(points), ncol);
}

NewtonReport solve_collocation(const CollocationSystem& system, const Eigen::VectorXd& p, Eigen::VectorXd& u,
                               const NewtonOptions& options) {
  auto solver = make_collocation_linear_solver(options.linear_solver, system);
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual, update;
  NewtonReport report;
  bool analysed = false;
  for (int it = 0; it <= options.max_iterations; ++it) {
    system.linearise(u, p, -1, nullptr, jacobian, residual);
    report.residual_norm = residual.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(report.residual_norm)) return report;
    if (it > 0 && report.update_norm <= options.tolerance && report.residual_norm <= options.tolerance) {
      report.converged = true;
      return report;
    }
    if (it == options.max_iterations) break;
    if (!analysed) {
      solver->analyze(jacobian);  // the pattern is fixed for this mesh: analyse once
      analysed = true;
    }
    solver->factorize(jacobian);
    update = solver->solve(-residual);
    report.update_norm = update.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(report.update_norm)) return report;
    u += update;
    report.iterations = it + 1;
  }
  return report;
}

int refined_ntst(const CollocationSystem& system, double relative_error, double tolerance, int max_ntst) {
  const int ntst = system.mesh().ntst();
  const double factor = std::pow(relative_error / tolerance, 1.0 / (system.mesh().ncol() + 1));
  const int wanted = static_cast<int>(std::ceil(1.2 * factor * ntst));
  return std::min(max_ntst, std::max(wanted, ntst + 1));
}

double refine_to_mesh_tolerance(std::shared_ptr<const CollocationSystem>& system, Eigen::VectorXd& u,
                                const Eigen::VectorXd& p, double tolerance, int max_ntst, const NewtonOptions& newton) {
  double error = estimate_mesh_error(*system, u).relative_error;
  while (tolerance > 0 && error > tolerance && system->mesh().ntst() < max_ntst) {
    const int ntst = refined_ntst(*system, error, tolerance, max_ntst);
    auto finer = std::make_shared<CollocationSystem>(system->model(), adapt_mesh(*system, u, ntst), system->symmetry(),
                                                     system->winding());
    Eigen::VectorXd moved = system->transfer(u, *finer);
    if (!solve_collocation(*finer, p, moved, newton).converged) break;
    system = std::move(finer);
    u = std::move(moved);
    error = estimate_mesh_error(*system, u).relative_error;
  }
  return error;
}

}  // namespace swimcont

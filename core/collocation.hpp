// CollocationSystem: the periodic-orbit boundary-value problem of a forced ODE, discretised
// by orthogonal collocation (docs/theory.md sections 1-2). With T = 2 pi / omega and t = T s,
//   dz/ds = T f(T s, z, p),  s in [0, span],  z(span) = B z(0),
// where span = 1, B = I for a full period, and span = 1/2, B = S (the model's symmetry
// sign) for a symmetric orbit z(t + T/2) = S z(t) computed on half a period (docs/theory.md section 5).
// Forced: no phase condition; the system is square, n * NTST * NCOL equations and unknowns.
//
// Rotating orbits (docs/theory.md section 12): a full-period orbit may wind in the model's angle
// states, z(1) = z(0) + c with c_i = k_i P_i for angle state i of period P_i (2 pi for an angle)
// and the winding k an integer vector (zero off the angle states). The offset is a constant, so
// only the wrapped end node changes: the Jacobian and the monodromy keep their form.
//
// Unknown layout: for interval j = 0..NTST-1 and node l = 0..NCOL-1, the n values of z at
// node l of interval j, at offset n * (j * NCOL + l). The right end of the last interval is
// not stored: it is B times the first node (periodicity by construction).
//
// Equations: for interval j (width h_j) and Gauss point c, the n rows at offset
// n * (j * NCOL + c) hold  sum_l D(c, l) z_{j,l} - h_j T f(T s_jc, sum_l L(c, l) z_{j,l}, p),
// i.e. the collocation equation multiplied by h_j (as AUTO-07p does): the Jacobian blocks are
// then O(1) whatever the mesh, and the residual is O(h) times the defect of the ODE.
#pragma once

#include "core/collocation_mesh.hpp"
#include "core/model.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace swimcont {

class IntervalExecutor;  // core/thread_pool.hpp

// The offset c of a rotating orbit, z(T) = z(0) + c, of winding k (empty: zero): c_i = k_i P_i on
// the model's angle states (period P_i). Throws Error for a winding of the wrong length or one
// that is nonzero on a state that is not an angle state (docs/theory.md section 12).
Eigen::VectorXd winding_offset(const Model& model, const Eigen::VectorXi& winding);
// The winding of a trajectory over one period: k_i = round((z_i(T) - z_i(0)) / P_i) on the angle
// states, 0 elsewhere (a state that is not an angle state does not wind).
Eigen::VectorXi winding_between(const Model& model, const Eigen::VectorXd& z_start, const Eigen::VectorXd& z_end);

enum class OrbitSymmetry {
  none,         // full period, z(1) = z(0)
  half_period,  // symmetric orbit on [0, 1/2], z(1/2) = S z(0)
};

class CollocationSystem {
 public:
  // Throws Error if half_period is asked of a model without symmetry, or for a winding (empty:
  // zero) that is not of length n, is nonzero on a state that is not an angle state, or is
  // nonzero on a half-period orbit (z(1/2) = S z(0) with S = -1 on an angle leaves it no winding).
  CollocationSystem(const Model& model, CollocationMesh mesh, OrbitSymmetry symmetry,
                    const Eigen::VectorXi& winding = {});

  const Model& model() const { return *model_; }
  const CollocationMesh& mesh() const { return mesh_; }
  OrbitSymmetry symmetry() const { return symmetry_; }
  int state_dimension() const { return n_; }
  int size() const { return size_; }  // unknowns = equations
  // The winding k (length n): z(1) = z(0) + boundary_offset(), boundary_offset_i = k_i P_i.
  const Eigen::VectorXi& winding() const { return winding_; }
  const Eigen::VectorXd& boundary_offset() const { return boundary_offset_; }
  bool rotating() const { return winding_.any(); }

  // The per-interval work of linearise, period_map_jacobian and measure_orbit's quadrature (and
  // the condensation solver's local eliminations) runs on this executor's threads, each with its
  // own model instance, when it was made for this system's model (else, or null: one thread).
  // The results are bitwise the same with any number of threads (core/thread_pool.hpp). How
  // the system computes, not what: settable on a const system. One caller at a time.
  // The system keeps a weak reference: when the executor's owner drops it, one thread again.
  void set_executor(const std::shared_ptr<const IntervalExecutor>& executor) const;
  // The executor to use (alive, threads > 1, this system's model), or null.
  std::shared_ptr<const IntervalExecutor> executor() const;

  // Collocation residual r(u, p).
  void residual(const Eigen::VectorXd& u, const Eigen::VectorXd& p, Eigen::VectorXd& r) const;

  // Residual and Jacobian at (u, p), assembled into `jacobian`, whose sparsity pattern is
  // built on the first call and then only its values are overwritten (so a solver's symbolic
  // factorisation can be reused while the mesh is unchanged).
  // Without border (free_parameter < 0): jacobian is size x size.
  // With border (free_parameter >= 0): jacobian is (size + 1) x (size + 1): column `size` holds
  // dr/dp[free_parameter] (at fixed s: omega enters through T and t = T s), row `size` holds
  // border_row (length size + 1, dense; zeros if border_row is null); residual has length size
  // (the caller appends its own). Not thread safe (member workspaces); allocates nothing once
  // the pattern exists, beyond what the model's evaluations do.
  void linearise(const Eigen::VectorXd& u, const Eigen::VectorXd& p, int free_parameter,
                 const Eigen::VectorXd* border_row, Eigen::SparseMatrix<double>& jacobian,
                 Eigen::VectorXd& residual) const;

  // dr/dp[k] at fixed s (dense column), for every k at once: size x parameter_count.
  Eigen::MatrixXd parameter_derivatives(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const;

  // Jacobian of the period map over the span from condensation of the collocation Jacobian
  // interval by interval (docs/theory.md section 2): for none, the monodromy M = dz(1)/dz(0); for
  // half_period, DP = S dz(1/2)/dz(0), whose eigenvalues squared are the Floquet multipliers.
  Eigen::MatrixXd period_map_jacobian(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const;
  // The same from a Jacobian that linearise() assembled at the orbit (bordered or not), without
  // evaluating the model again: the multipliers nearly for free after a Newton step. Needs
  // NTST >= 2 (with one interval, two blocks share their positions in the matrix).
  Eigen::MatrixXd period_map_jacobian(const Eigen::SparseMatrix<double>& jacobian) const;

  // The layout of the Jacobian linearise() assembles, for structured solvers (condensation,
  // core/condensation_solver.hpp). True when `matrix` has this system's pattern, unbordered
  // (size x size) or bordered ((size + 1) x (size + 1)).
  bool is_linearised_pattern(const Eigen::SparseMatrix<double>& matrix) const;
  // Position in the CSC value array of the entry (Gauss point 0, component 0) of interval j's
  // block for node l (0..ncol; ncol is the interval's right end: node 0 of interval j + 1, for
  // the last interval node 0 of interval 0, stored times B) and column component k; the block's
  // n * ncol rows (Gauss point c, component i at + c * n + i) are consecutive. Needs NTST >= 2
  // (with one interval, two blocks share their positions).
  int block_value_position(int j, int l, int k, bool bordered) const {
    const int ncol = mesh_.ncol(), ntst = mesh_.ntst();
    const int node = (l == ncol) ? (j + 1 < ntst ? j + 1 : 0) * ncol : j * ncol + l;
    return value_positions_[(j * (ncol + 1) + l) * n_ + k] + (bordered ? n_ * node + k : 0);
  }

  // The orbit at normalised time s in [0, 1] (beyond the span, by the symmetry: z(s + 1/2) = S z(s),
  // and by the winding: z(s + 1) = z(s) + boundary_offset()).
  Eigen::VectorXd evaluate(const Eigen::VectorXd& u, double s) const;
  // The same into z (n values), without allocating (output at many points).
  void evaluate(const Eigen::VectorXd& u, double s, double* z) const;
  // Its derivative dz/ds.
  Eigen::VectorXd evaluate_derivative(const Eigen::VectorXd& u, double s) const;
  // Node values of a function of s (an initial guess).
  Eigen::VectorXd discretise(const std::function<Eigen::VectorXd(double)>& z_of_s) const;
  // The same orbit on another mesh or formulation (interpolation; half -> full extends by symmetry).
  Eigen::VectorXd transfer(const Eigen::VectorXd& u, const CollocationSystem& target) const;

  // Weights w (length size) such that sum_i w_i a_i b_i approximates the integral over [0, span]
  // of a(s) . b(s) ds, exact for the piecewise interpolants (the arclength inner product).
  const Eigen::VectorXd& inner_product_weights() const { return weights_; }
  // Normalised time of each node (length NTST * NCOL).
  std::vector<double> node_times() const;

 private:
  const Model* model_;
  CollocationMesh mesh_;
  OrbitSymmetry symmetry_;
  int n_ = 0;
  int size_ = 0;
  Eigen::VectorXd boundary_sign_;  // diagonal of B
  Eigen::VectorXi winding_;
  Eigen::VectorXd boundary_offset_;  // z(span) = B z(0) + boundary_offset_
  Eigen::VectorXd weights_;
  // The node values of interval j (l = 0..ncol); the right end of the last interval is B z(0) + offset.
  const double* node_pointer(const double* u, int j, int l, double* wrapped) const;
  // Node values of interval j combined with weights (ncol + 1 of them), into z (n values).
  void combine_nodes(const Eigen::VectorXd& u, int j, const double* weight, double* z) const;
  static constexpr int kMaxNodes = 8;  // ncol + 1 for the largest NCOL (7)
  // Writes the pattern (values zero) of the unbordered or bordered Jacobian into `matrix`.
  void build_pattern(bool bordered, Eigen::SparseMatrix<double>& matrix) const;
  // True when `matrix` already has this system's (bordered or unbordered) pattern.
  bool has_pattern(bool bordered, const Eigen::SparseMatrix<double>& matrix) const;
  // Product of the interval transition matrices (condensation) given the blocks
  // A(c, l) = D(c, l) I - h_j T L(c, l) f_z of interval j, written by `block(j, a_left, a_right)`.
  // blocks(j, worker, a_left, a_right) writes interval j's blocks (worker: the executor's thread).
  Eigen::MatrixXd condense(const std::function<void(int, int, Eigen::MatrixXd&, Eigen::MatrixXd&)>& blocks) const;

  int parameter_count_ = 0;
  // Unbordered CSC pattern: column starts (size + 1) and row indices; the bordered pattern
  // appends row `size` to every column and one dense last column, so an unbordered position
  // p in column c becomes p + c there.
  std::vector<int> column_start_;
  std::vector<int> row_index_;
  // Position in the unbordered CSC value array of the entry (row of Gauss point 0, component
  // 0) of the block of interval j, node l, column component k: value_positions_[(j * (ncol + 1)
  // + l) * n + k]. The block's rows (Gauss point c, component i) follow at + c * n + i: they are
  // consecutive rows of one column.
  std::vector<int> value_positions_;
  // Workspaces of residual / linearise, one per executor worker (so that they allocate
  // nothing once sized). A system is used by one caller at a time.
  struct Workspace {
    Eigen::VectorXd z, dz, f, ft, wrapped, fp_column;
    Eigen::MatrixXd fz, fp;
    std::vector<int> block_start;  // linearise_interval: where each block column starts, (ncol + 1) n
  };
  Workspace& workspace(int worker) const;
  mutable std::vector<Workspace> workspaces_;
  mutable std::weak_ptr<const IntervalExecutor> executor_;
  // What every interval of one linearise call shares (see there).
  struct LineariseTask {
    const double* u;
    const double* p;
    int free_parameter;        // < 0: unbordered
    bool bordered, summed;     // summed: one interval, whose blocks share positions
    bool omega_free;           // the free parameter is omega (f_t needed)
    double period, omega;
    double* values;            // the Jacobian's CSC values
    double* border_column;     // its last column's values (bordered)
    double* residual;
  };
  // Interval j of linearise, with worker's model and workspace. N > 0 is the state dimension
  // fixed at compile time (few-state models, where the loops over the n components would cost
  // more in overhead than in arithmetic), 0 takes it from n_; NCOL > 0 likewise the mesh's NCOL.
  // The same arithmetic either way.
  template <int N, int NCOL = 0>
  void linearise_interval(int j, int worker, const Model& model, const LineariseTask& task) const;
  // linearise_interval for intervals begin..end - 1, dispatched on the state dimension.
  void linearise_intervals(int begin, int end, int worker, const Model& model, const LineariseTask& task) const;
};

// The distance of two orbits of one model modulo its angle states (docs/theory.md section 12):
// max over `samples` times s of |z_a(s) - z_b(s) - m P| (max norm), with m_i the whole number of
// periods P_i between the two orbits' sample means in angle state i (0 elsewhere). The case-3
// gaits about phi_1 = pi and -pi are one orbit (distance ~0) once phi_1 is an angle state.
double distance_modulo_angles(const CollocationSystem& a, const Eigen::VectorXd& ua, const CollocationSystem& b,
                              const Eigen::VectorXd& ub, int samples = 64);

// AUTO-07p's error estimate of the solution u of `system` (see adapt_mesh), per mesh interval.
struct MeshErrorEstimate {
  Eigen::VectorXd density;         // |z^(NCOL+1)|^(1/(NCOL+1)), smoothed, per interval
  Eigen::VectorXd interval_error;  // h_j^(NCOL+1) |z^(NCOL+1)|: the local error's size on interval j
  // The error of the orbit, max over s of |z(s) - z_exact(s)|, estimated as max interval_error
  // times the interpolation constant of the Gauss nodes (NCOL!^2 / ((2 NCOL)! (NCOL+1)!)):
  // 0.22-5.5 times the true error on the swimmer's orbits (tests/swimmer_orbit_test).
  double error = 0.0;
  double relative_error = 0.0;     // error / max(1, max |z|)
  double nonuniformity = 1.0;      // max interval_error / that of the mesh equidistributing it (>= 1)
};
MeshErrorEstimate estimate_mesh_error(const CollocationSystem& system, const Eigen::VectorXd& u);

// A new mesh of ntst intervals on the same span that equidistributes AUTO-07p's error
// estimate for the solution u of `system`: the NCOL-th derivative of the piecewise polynomial
// is constant per interval, its jumps across mesh points estimate the (NCOL + 1)-th derivative
// z^(NCOL+1), and the local error behaves as h^(NCOL+1) |z^(NCOL+1)|, so the new mesh
// equidistributes the integral of |z^(NCOL+1)|^(1 / (NCOL + 1)). For half_period the solution
// continues past s = 1/2 as S z(s - 1/2), so the estimate wraps with the symmetry sign and the
// full orbit's mesh (this one and its image shifted by 1/2) stays symmetric. Transfer u to the
// new mesh with `transfer` and re-solve.
CollocationMesh adapt_mesh(const CollocationSystem& system, const Eigen::VectorXd& u, int ntst);

// Newton's method on the collocation equations alone (fixed parameters), for starting orbits.
struct NewtonOptions {
  double tolerance = 1e-10;   // on the max-norm of the update and of the residual
  int max_iterations = 20;
  std::string linear_solver = "condensation";  // make_collocation_linear_solver name (condensation_solver.hpp)
};
struct NewtonReport {
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;
  double update_norm = 0.0;
};
NewtonReport solve_collocation(const CollocationSystem& system, const Eigen::VectorXd& p, Eigen::VectorXd& u,
                               const NewtonOptions& options = {});

// The defaults of the mesh's error control, for every orbit a run computes (continuation,
// optimisation, single orbits): the estimated relative error above which NTST grows, and the
// largest NTST it may reach (on the half period of a symmetric orbit).
constexpr double kDefaultMeshTolerance = 1e-7;
constexpr int kDefaultMaxNtst = 400;

// The NTST whose equidistributed mesh brings an error estimate relative_error down to tolerance
// (the local error is O(h^(NCOL+1))), with a margin of 1.2; at least one more than now, at most max_ntst.
int refined_ntst(const CollocationSystem& system, double relative_error, double tolerance, int max_ntst);

// A solved orbit u of `system` re-solved on finer meshes until its error estimate
// (estimate_mesh_error) is within tolerance or NTST reaches max_ntst (tolerance 0: the mesh
// stays). The last mesh whose Newton converged is kept (system and u replaced); returns the
// estimated relative error of the orbit returned.
double refine_to_mesh_tolerance(std::shared_ptr<const CollocationSystem>& system, Eigen::VectorXd& u,
                                const Eigen::VectorXd& p, double tolerance, int max_ntst,
                                const NewtonOptions& newton = {});

}  // namespace swimcont

// The corrector of a continuation run (internal to continuation/): the linear-algebra workspace
// of the current mesh, Newton on the pseudo-arclength system, tangents, multipliers, and the
// making of a branch point with what its test functions read (docs/theory.md sections 2, 6, 7).
// The stepper (stepper.cpp), the test functions (test_functions.cpp) and branch switching
// (branch_switching.cpp) all work through it.
#pragma once

#include "continuation/continuation.hpp"
#include "continuation/test_functions.hpp"
#include "core/condensation_solver.hpp"
#include "core/errors.hpp"
#include "core/thread_pool.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace swimcont {

namespace detail {
// z(s + 1/2) - S z(s) at `samples` times s in [0, 1/2), stacked, and max |z| over them: zero
// on the symmetric set; the samples change direction where a full-period branch crosses that
// set (at a pitchfork of the symmetric branch, docs/theory.md section 8).
struct SymmetryGap {
  Eigen::VectorXd gap;
  double scale = 0.0;
};
SymmetryGap symmetry_gap(const CollocationSystem& system, const Eigen::VectorXd& u, int samples);

// Samples of the symmetry gap a node keeps: enough to see the direction of the asymmetric part.
constexpr int kGapSamples = 64;

// Newton's stopping test (Deuflhard's a-posteriori estimate, as in NLEQ and KINSOL): converged
// when the update is below the tolerance, or when the contraction theta = size / previous
// (the last two updates' sizes) is below 1/2 and bounds the error left after this update,
// theta / (1 - theta) size, below the tolerance. The bound alone would also stop after updates
// of 1e-6 (theta 1e-5); `reuse` caps the last update at what lets the last factorisation (at
// the iterate before it) serve the converged point's tangent and multipliers
// (Impl::linearised_at): past that the iteration saved would be spent factorising again.
inline bool newton_converged(double size, double previous, double tolerance, double reuse) {
  if (size < tolerance) return true;
  if (!(previous > 0.0) || !std::isfinite(previous) || size > reuse) return false;
  const double theta = size / previous;
  return theta < 0.5 && theta / (1.0 - theta) * size < tolerance;
}
}  // namespace detail

using namespace detail;

struct ContinuationRun::Impl {
  const Model& model;
  const ContinuationSettings& settings;
  const int k;  // free parameter index
  Eigen::VectorXd base;

  std::shared_ptr<const CollocationSystem> system;
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd residual;
  std::unique_ptr<SparseLinearSolver> solver;
  bool analyzed = false;
  int N = 0;
  std::string last_failure;  // why the last correction or tangent failed, for the stop reason
  double parameter_weight = 1.0;  // theta of the continuation norm for the parameter component
  // Where `jacobian` and the solver's factors were last linearised, with which border: the
  // tangent and the multipliers of a converged point reuse them (linearised_at).
  bool linearised = false;
  Eigen::VectorXd linearised_u, linearised_border;
  double linearised_lambda = 0.0;
  // Pitchforks located on the symmetric branches traced so far: where asymmetric branches end.
  std::vector<SpecialPoint> symmetric_pitchforks;
  // The threads of the per-interval work, one model instance each (null: one thread). Every
  // system the run works on is given it (use); they keep only a weak reference.
  std::shared_ptr<const IntervalExecutor> executor;
  // The iterations the last successful correction would have taken with the plain test (an
  // update below the tolerance), which the step control is calibrated on (newton_converged).
  int plain_iterations = 0;
  // Newton workspaces (no allocation inside the corrector's loop once sized).
  Eigen::VectorXd parameters_work, rhs_work, delta_work;

  Impl(const Model& m, const ContinuationSettings& s, int index, Eigen::VectorXd p)
      : model(m), settings(s), k(index), base(std::move(p)) {
    const int threads = resolve_thread_count(settings.threads);
    try {
      if (threads > 1) executor = std::make_shared<IntervalExecutor>(model, threads);
    } catch (const Error&) {
      executor.reset();  // a model that cannot make a second instance runs on one thread
    }
  }

  void use(std::shared_ptr<const CollocationSystem> s) {
    if (s == system) return;
    system = std::move(s);
    system->set_executor(executor);
    N = system->size();
    jacobian = Eigen::SparseMatrix<double>();
    solver = make_collocation_linear_solver(settings.linear_solver, *system);
    analyzed = false;
    linearised = false;
  }

  Eigen::VectorXd params(double lambda) const {
    Eigen::VectorXd p = base;
    p[k] = lambda;
    return p;
  }

  // Parameter weight of the norm: with log_scale, arclength measures relative parameter change.
  void set_scale(double lambda) {
    parameter_weight = settings.log_scale ? 1.0 / std::max(lambda * lambda, 1e-300) : 1.0;
  }
  double parameter_scale(double lambda) const { return settings.log_scale ? std::abs(lambda) : 1.0; }

  // W x: the continuation inner product <x, y> = x^T W y over (u, lambda).
  Eigen::VectorXd weighted(const Eigen::VectorXd& x) const {
    Eigen::VectorXd out(N + 1);
    out.head(N) = system->inner_product_weights().cwiseProduct(x.head(N)) / system->mesh().span();
    out[N] = parameter_weight * x[N];
    return out;
  }
  double norm(const Eigen::VectorXd& x) const { return std::sqrt(weighted(x).dot(x)); }

  bool factorize(const Eigen::VectorXd& u, double lambda, const Eigen::VectorXd& border) {
    linearised = false;
    parameters_work = base;  // same size after the first call: no allocation
    parameters_work[k] = lambda;
    system->linearise(u, parameters_work, k, &border, jacobian, residual);
    try {
      if (!analyzed) {
        solver->analyze(jacobian);
        analyzed = true;
      }
      solver->factorize(jacobian);
    } catch (const NumericalError& e) {
      last_failure = e.what();
      return false;
    }
    linearised_u = u;
    linearised_lambda = lambda;
    linearised_border = border;
    linearised = true;
    return true;
  }

  // How far (in the corrector's measure of an update) a factorisation may lie from a point and
  // still serve as that point's: its tangent and multipliers.
  double reuse_tolerance() const { return std::min(10.0 * settings.newton_tolerance, 1e-8); }

  // True when the last factorisation is that of a point (u, lambda) to the corrector's own
  // accuracy: a converged corrector's last linearisation is at its previous iterate, which
  // differs from the result by the last update, within reuse_tolerance() (newton_converged).
  bool linearised_at(const Eigen::VectorXd& u, double lambda) const {
    if (!linearised || linearised_u.size() != u.size()) return false;
    return (u - linearised_u).cwiseAbs().maxCoeff() / (1.0 + u.cwiseAbs().maxCoeff()) +
               std::abs(lambda - linearised_lambda) / (1.0 + std::abs(lambda)) <=
           reuse_tolerance();
  }

  // Newton on F(u, lambda) = 0 with the linear constraint border . (u, lambda) = c.
  // Returns the number of iterations, or -1 on failure (the inputs are then unchanged).
  int correct(Eigen::VectorXd& u, double& lambda, const Eigen::VectorXd& border, double c,
              int max_iterations = 0) {
    CorrectorCounts::Use& use = corrector_counts().of(current_correction_use());
    use.corrections.fetch_add(1, std::memory_order_relaxed);
    const int its = newton(u, lambda, border, c, max_iterations, use);
    if (its < 0) use.failures.fetch_add(1, std::memory_order_relaxed);
    return its;
  }

  int newton(Eigen::VectorXd& u, double& lambda, const Eigen::VectorXd& border, double c, int max_iterations,
             CorrectorCounts::Use& use) {
    if (max_iterations <= 0) max_iterations = settings.newton_max_iterations;
    Eigen::VectorXd uu = u;
    double ll = lambda;
    double previous = std::numeric_limits<double>::infinity();
    Eigen::VectorXd& rhs = rhs_work;
    Eigen::VectorXd& delta = delta_work;
    rhs.resize(N + 1);
    corrector_counts().corrections.fetch_add(1, std::memory_order_relaxed);
    for (int it = 1; it <= max_iterations; ++it) {
      corrector_counts().iterations.fetch_add(1, std::memory_order_relaxed);
      use.iterations.fetch_add(1, std::memory_order_relaxed);
      try {
        if (!factorize(uu, ll, border)) return -1;
      } catch (const ModelEvaluationError& e) {
        last_failure = e.what();
        return -1;
      }
      rhs.head(N) = -residual;
      rhs[N] = c - border.head(N).dot(uu) - border[N] * ll;
      solver->solve_into(rhs, delta);
      if (!delta.allFinite()) {
        last_failure = "the Newton update is not finite";
        return -1;
      }
      uu += delta.head(N);
      ll += delta[N];
      const double size = delta.head(N).cwiseAbs().maxCoeff() / (1.0 + uu.cwiseAbs().maxCoeff()) +
                          std::abs(delta[N]) / (1.0 + std::abs(ll));
      if (newton_converged(size, previous, settings.newton_tolerance, reuse_tolerance())) {
        u = uu;
        lambda = ll;
        // Stopped by the bound: the plain test would have taken one more iteration (its update,
        // about theta size, is below the bound and so below the tolerance).
        plain_iterations = it + (size < settings.newton_tolerance ? 0 : 1);
        return it;
      }
      if (it > 2 && size > 2.0 * previous && max_iterations <= settings.newton_max_iterations) {
        last_failure = "Newton diverged";
        return -1;  // diverging (the start point, far from converged, gets more latitude)
      }
      previous = size;
    }
    last_failure = "Newton did not converge in " + std::to_string(max_iterations) + " iterations";
    return -1;
  }

  // Unit tangent at a converged point, oriented along `reference` (<t, reference> > 0).
  // reuse: the last factorisation is the corrector's at this point with border W reference
  // (its last iterate differs from u by less than the Newton tolerance), so no new LU. The
  // same reuse happens unasked when the last factorisation is at this point with that border
  // (a corrector with border W reference converged here, as in the location of special points).
  bool tangent(const Eigen::VectorXd& u, double lambda, const Eigen::VectorXd& reference, Eigen::VectorXd& t,
               bool reuse = false) {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(N + 1);
    rhs[N] = 1.0;
    try {
      if (!reuse) {
        const Eigen::VectorXd border = weighted(reference);
        const bool current = linearised_at(u, lambda) && linearised_border.size() == border.size() &&
                             linearised_border == border;
        // The factorisation at this point with the natural border e_lambda (a corrector at
        // fixed parameter: user points, range ends, a mesh change, the start) serves as well:
        // [J; b^T] t = e_{N+1} makes t a null vector of J for any border b, so only the
        // orientation is left to fix. Not near a fold, where the natural border makes the
        // matrix ill-conditioned: there (the parameter takes under 5 % of the tangent's
        // length) the border W reference is factorised as before.
        if (!current && linearised_at(u, lambda) && linearised_border.size() == N + 1 &&
            linearised_border[N] == 1.0 && linearised_border.head(N).isZero(0.0)) {
          solver->solve_into(rhs, t);
          const double n = norm(t);
          if (std::isfinite(n) && n > 0.0 && std::sqrt(parameter_weight) * std::abs(t[N]) / n >= 0.05) {
            t /= weighted(reference).dot(t) < 0.0 ? -n : n;
            return true;
          }
        }
        if (!current && !factorize(u, lambda, border)) return false;
      }
    } catch (const ModelEvaluationError& e) {
      last_failure = e.what();
      return false;
    }
    solver->solve_into(rhs, t);
    const double n = norm(t);
    if (!std::isfinite(n) || n == 0.0) return false;
    t /= n;
    return true;
  }

  // Multipliers and stability of a converged orbit. The period map's Jacobian comes from
  // condensing the Jacobian the corrector last assembled when that was at this point
  // (docs/theory.md section 2: no model evaluation), else from a new linearisation.
  // With the condensation solver the map comes from its factors (condensed_period_map: n x n
  // work per interval, no further factorisation).
  void compute_multipliers(BranchPoint& point) const {
    const bool assembled_here = system->mesh().ntst() >= 2 && linearised_at(point.u, point.p[k]);
    Eigen::MatrixXd map;
    if (!assembled_here)
      map = system->period_map_jacobian(point.u, point.p);
    else if (!condensed_period_map(*solver, map) || !map.allFinite())
      map = system->period_map_jacobian(jacobian);
    const bool half = system->symmetry() == OrbitSymmetry::half_period;
    point.multipliers = floquet_multipliers_of_map(map, half);
    if (half) point.half_map_eigenvalues = point.multipliers.map_eigenvalues;  // eig(DP), already computed
    else point.half_map_eigenvalues.resize(0);
    point.stable = point.multipliers.stable(settings.stability_tolerance);
  }

  // A point of the branch: everything about it (needs == nullptr), or, for the trial points of
  // a location, what the one test being located needs (TestFunction::needs: multipliers for the
  // bifurcation tests, measures for a zero, the two displaced orbits for an extremum).
  PointState make_node(const Eigen::VectorXd& u, double lambda, const Eigen::VectorXd& tangent, int iterations,
                       double step, const TestNeeds* needs = nullptr) {
    PointState node;
    node.lambda = lambda;
    node.point.system = system;
    node.point.u = u;
    node.point.p = params(lambda);
    node.point.tangent = tangent;
    node.point.newton_iterations = iterations;
    node.point.step = step;
    const TestNeeds wanted = needs ? *needs : TestNeeds::everything();
    if (wanted.multipliers) compute_multipliers(node.point);
    if (wanted.measures) node.point.measures = measure_orbit(*system, u, node.point.p);
    node.tests = evaluate_test_inputs(*this, node.point, wanted);
    if (!needs && system->symmetry() == OrbitSymmetry::none && model.symmetry_sign())
      node.symmetry_gap = symmetry_gap(*system, u, kGapSamples).gap;
    return node;
  }

  // Moves a converged node onto another discretisation of its orbit: interpolated onto the new
  // mesh, re-solved at the same parameter, its tangent carried over and renewed. On failure the
  // node and the system are left as they were.
  bool move_node(std::shared_ptr<const CollocationSystem> target, PointState& node) {
    auto old_system = system;
    const int n_old = N;
    Eigen::VectorXd uu = old_system->transfer(node.point.u, *target);
    const Eigen::VectorXd tu = old_system->transfer(node.point.tangent.head(n_old), *target);
    use(target);
    Eigen::VectorXd t(N + 1);
    t << tu, node.point.tangent[n_old];
    double ll = node.lambda;
    Eigen::VectorXd natural = Eigen::VectorXd::Zero(N + 1);
    natural[N] = 1.0;
    Eigen::VectorXd renewed;
    if (correct(uu, ll, natural, ll) >= 0 && tangent(uu, ll, t, renewed)) {
      node = make_node(uu, ll, renewed, node.point.newton_iterations, node.point.step);
      return true;
    }
    use(old_system);
    return false;
  }

  // The NTST the mesh of orbit u should have, or 0 when the mesh is fine as it is. With a
  // tolerance: when the error estimate (estimate_mesh_error) exceeds it, the NTST whose
  // equidistributed mesh meets it (the local error is O(h^(NCOL+1))), with a margin; when the
  // error is within 10x of it and the intervals' errors are uneven, the same NTST redistributed;
  // else nothing (a mesh far more accurate than asked is left alone: moving it costs a solve).
  // Without a tolerance (NTST fixed), always the same NTST (AUTO-07p's periodic adaptation).
  int mesh_intervals_needed(const Eigen::VectorXd& u) const {
    const CollocationMesh& mesh = system->mesh();
    const double tolerance = settings.mesh_tolerance;
    if (!(tolerance > 0)) return mesh.ntst();
    const MeshErrorEstimate estimate = estimate_mesh_error(*system, u);
    const int limit = settings.max_ntst * (system->symmetry() == OrbitSymmetry::half_period ? 1 : 2);
    if (estimate.relative_error > tolerance && mesh.ntst() < limit) {
      const double factor =
          1.2 * std::pow(estimate.relative_error / (estimate.nonuniformity * tolerance), 1.0 / (mesh.ncol() + 1));
      if (factor > 1.0) return std::min(limit, static_cast<int>(std::ceil(factor * mesh.ntst())));
    }
    // Measured nonuniformity right after an adaptation: 1.04-2.2 (the estimate is noisy).
    constexpr double kUneven = 2.5;
    return estimate.relative_error > 0.1 * tolerance && estimate.nonuniformity > kUneven ? mesh.ntst() : 0;
  }

  // Measures of the orbit displaced by h along the point's tangent (amplitudes only when an
  // extremum of one is tracked: they cost a search for the extrema of the polynomial).
  OrbitMeasures measures_along_tangent(const BranchPoint& point, double h) const {
    const Eigen::VectorXd& t = point.tangent;
    const Eigen::VectorXd u = point.u + h * t.head(N);
    bool amplitudes = false;
    for (const auto& name : settings.extremum_observables) amplitudes = amplitudes || name.starts_with("amplitude_");
    return measure_orbit(*system, u, params(point.p[k] + h * t[N]), amplitudes);
  }
};

}  // namespace swimcont

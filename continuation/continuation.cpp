#include "continuation/continuation.hpp"

#include "core/condensation_solver.hpp"
#include "core/errors.hpp"
#include "core/thread_pool.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace swimcont {

const char* to_string(SpecialPointType type) {
  switch (type) {
    case SpecialPointType::fold: return "fold";
    case SpecialPointType::pitchfork: return "pitchfork";
    case SpecialPointType::period_doubling: return "period_doubling";
    case SpecialPointType::torus: return "torus";
    case SpecialPointType::zero: return "zero";
    case SpecialPointType::extremum: return "extremum";
    case SpecialPointType::user: return "user";
    case SpecialPointType::branch_point: return "branch_point";
  }
  return "?";
}

namespace {
constexpr StopReason kStopReasons[] = {StopReason::none,           StopReason::range_end,
                                       StopReason::meets_symmetric_branch, StopReason::max_points,
                                       StopReason::step_below_minimum, StopReason::start_not_converged,
                                       StopReason::singular_start, StopReason::interrupted,
                                       StopReason::error,          StopReason::closes_modulo_2pi,
                                       StopReason::not_continued};

void set_stop(Branch& branch, StopReason reason, std::string message) {
  branch.stop = reason;
  branch.stop_message = std::move(message);
}
}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::range_end: return "range_end";
    case StopReason::meets_symmetric_branch: return "meets_symmetric_branch";
    case StopReason::max_points: return "max_points";
    case StopReason::step_below_minimum: return "step_below_minimum";
    case StopReason::start_not_converged: return "start_not_converged";
    case StopReason::singular_start: return "singular_start";
    case StopReason::interrupted: return "interrupted";
    case StopReason::error: return "error";
    case StopReason::closes_modulo_2pi: return "closes_modulo_2pi";
    case StopReason::not_continued: return "not_continued";
  }
  return "?";
}

std::optional<StopReason> parse_stop_reason(std::string_view text) {
  for (StopReason r : kStopReasons)
    if (text == to_string(r)) return r;
  return std::nullopt;
}

bool is_regular_end(StopReason reason) {
  return reason == StopReason::range_end || reason == StopReason::meets_symmetric_branch ||
         reason == StopReason::closes_modulo_2pi;
}

double orbit_norm(const CollocationSystem& system, const Eigen::VectorXd& u) {
  const Eigen::VectorXd& w = system.inner_product_weights();
  return std::sqrt(w.dot(u.cwiseProduct(u)) / system.mesh().span());
}

namespace {

// z(s + 1/2) - S z(s) at `samples` times s in [0, 1/2), stacked, and max |z| over them: zero
// on the symmetric set; the samples change direction where a full-period branch crosses that
// set (at a pitchfork of the symmetric branch, docs/theory.md section 8).
struct SymmetryGap {
  Eigen::VectorXd gap;
  double scale = 0.0;
};

SymmetryGap symmetry_gap(const CollocationSystem& system, const Eigen::VectorXd& u, int samples) {
  const Eigen::VectorXd& sign = *system.model().symmetry_sign();
  const int n = system.state_dimension();
  SymmetryGap out;
  out.gap.resize(static_cast<Eigen::Index>(samples) * n);
  for (int k = 0; k < samples; ++k) {
    const double s = 0.5 * k / samples;
    const Eigen::VectorXd z = system.evaluate(u, s);
    out.gap.segment(k * n, n) = system.evaluate(u, s + 0.5) - sign.cwiseProduct(z);
    out.scale = std::max(out.scale, z.cwiseAbs().maxCoeff());
  }
  return out;
}

}  // namespace

double asymmetry(const CollocationSystem& system, const Eigen::VectorXd& u) {
  if (!system.model().symmetry_sign()) return std::numeric_limits<double>::infinity();
  if (system.symmetry() == OrbitSymmetry::half_period) return 0.0;
  const SymmetryGap g = symmetry_gap(system, u, 4 * system.mesh().ntst());
  return g.gap.cwiseAbs().maxCoeff() / std::max(g.scale, 1e-300);
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative asymmetry below which a full-period orbit is taken to lie on the symmetric set.
constexpr double kSymmetricSet = 1e-2;

// Test-function values at one point (docs/theory.md section 7).
struct TestValues {
  double fold = kNaN;      // parameter component of the tangent
  double branch = kNaN;    // symmetric branch: det(I + DP) (pitchfork); full: det(I - M) (branch point)
  double doubling = kNaN;  // full branch: det(I + M)
  int unstable_pairs = 0;  // complex pairs (of DP, or of M) outside the unit circle
  double pair_distance = kNaN;  // |mu| - 1 of the complex pair nearest the unit circle
  double pair_angle = kNaN;     // its argument
  std::vector<double> zeros;
  std::vector<double> extrema;
};

bool sign_change(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) && a != 0.0 && b != 0.0 && (a < 0) != (b < 0);
}

// Step in arclength of the central differences behind the extremum test (docs/theory.md section 7).
constexpr double kExtremumStep = 3e-5;

// Significance of the zero and extremum tests of an observable f between two points
// (docs/theory.md section 7, "rounding"): f is known to about 1e3 eps S, with S the larger of
// |f| at either point and the orbits' scale max |z| (the collocation unknowns). A sign change of f
// is noise when |f| is below that level at both points (d of a swimmer that does not move: 1e-15);
// a sign change of df/dsigma is noise when f is, or when the differences f(sigma + h) - f(sigma - h)
// = 2 h df/dsigma behind the derivative are below that level at both points (a flat f).
double rounding_level(double f_a, double f_b, const Eigen::VectorXd& u_a, const Eigen::VectorXd& u_b) {
  const double scale = std::max({std::abs(f_a), std::abs(f_b), u_a.lpNorm<Eigen::Infinity>(),
                                 u_b.lpNorm<Eigen::Infinity>()});
  return 1e3 * std::numeric_limits<double>::epsilon() * scale;
}

// What kind of special point a sign change of each test announces.
struct Detection {
  SpecialPointType type;
  std::string observable;
  int index = -1;  // into zeros / extrema
  enum Test { fold, branch, doubling, torus, zero, extremum } test;
};

double test_value(const TestValues& t, const Detection& d) {
  switch (d.test) {
    case Detection::fold: return t.fold;
    case Detection::branch: return t.branch;
    case Detection::doubling: return t.doubling;
    case Detection::torus: return t.pair_distance;
    case Detection::zero: return t.zeros[d.index];
    case Detection::extremum: return t.extrema[d.index];
  }
  return kNaN;
}

// The full-period mesh of a half-period mesh: the same intervals repeated on [1/2, 1].
CollocationMesh doubled_mesh(const CollocationMesh& half) {
  std::vector<double> points = half.points();
  for (size_t i = 1; i < half.points().size(); ++i) points.push_back(half.points()[i] + half.span());
  return CollocationMesh(points, half.ncol());
}

// A point on the branch in continuation coordinates, with what is needed to test and store it.
struct Node {
  BranchPoint point;
  TestValues tests;
  double lambda = 0.0;
  Eigen::VectorXd symmetry_gap;  // full-period branch of a symmetric model: symmetry_gap samples
};

// Samples of the symmetry gap a node keeps: enough to see the direction of the asymmetric part.
constexpr int kGapSamples = 64;

}  // namespace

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

  // True when the last factorisation is that of a point (u, lambda) to the corrector's own
  // accuracy: a converged corrector's last linearisation is at its previous iterate, which
  // differs from the result by the last update, below the Newton tolerance in this measure.
  bool linearised_at(const Eigen::VectorXd& u, double lambda) const {
    if (!linearised || linearised_u.size() != u.size()) return false;
    const double tolerance = std::min(10.0 * settings.newton_tolerance, 1e-8);
    return (u - linearised_u).cwiseAbs().maxCoeff() / (1.0 + u.cwiseAbs().maxCoeff()) +
               std::abs(lambda - linearised_lambda) / (1.0 + std::abs(lambda)) <=
           tolerance;
  }

  // Newton on F(u, lambda) = 0 with the linear constraint border . (u, lambda) = c.
  // Returns the number of iterations, or -1 on failure (the inputs are then unchanged).
  int correct(Eigen::VectorXd& u, double& lambda, const Eigen::VectorXd& border, double c,
              int max_iterations = 0) {
    if (max_iterations <= 0) max_iterations = settings.newton_max_iterations;
    Eigen::VectorXd uu = u;
    double ll = lambda;
    double previous = std::numeric_limits<double>::infinity();
    Eigen::VectorXd& rhs = rhs_work;
    Eigen::VectorXd& delta = delta_work;
    rhs.resize(N + 1);
    for (int it = 1; it <= max_iterations; ++it) {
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
      if (size < settings.newton_tolerance) {
        u = uu;
        lambda = ll;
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

  // A point of the branch: everything about it (only == nullptr), or, for the trial points of a
  // location, what the one test being located needs (multipliers for the bifurcation tests,
  // measures for a zero, the two displaced orbits for an extremum).
  Node make_node(const Eigen::VectorXd& u, double lambda, const Eigen::VectorXd& tangent, int iterations,
                 double step, const Detection* only = nullptr) {
    Node node;
    node.lambda = lambda;
    node.point.system = system;
    node.point.u = u;
    node.point.p = params(lambda);
    node.point.tangent = tangent;
    node.point.newton_iterations = iterations;
    node.point.step = step;
    const bool bifurcation_test = only && (only->test == Detection::branch || only->test == Detection::doubling ||
                                           only->test == Detection::torus);
    if (!only || bifurcation_test) compute_multipliers(node.point);
    if (!only || only->test == Detection::zero) node.point.measures = measure_orbit(*system, u, node.point.p);
    node.tests = evaluate_tests(node.point, only);
    if (!only && system->symmetry() == OrbitSymmetry::none && model.symmetry_sign())
      node.symmetry_gap = symmetry_gap(*system, u, kGapSamples).gap;
    return node;
  }

  // Moves a converged node onto another discretisation of its orbit: interpolated onto the new
  // mesh, re-solved at the same parameter, its tangent carried over and renewed. On failure the
  // node and the system are left as they were.
  bool move_node(std::shared_ptr<const CollocationSystem> target, Node& node) {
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

  // An asymmetric branch whose step a -> b crosses the symmetric set (the symmetry gap changes
  // direction) next to a pitchfork already located on a symmetric branch ends on that
  // pitchfork's orbit, exact on the doubled mesh of its half period (docs/theory.md section 8). Locating the
  // crossing anew would be Newton at a singular point, where the two branches meet. On success
  // a is moved onto that mesh (so that the step's zeros can still be located between a and the
  // end) and `end` holds the pitchfork's orbit, its bifurcation and extremum tests blank: its
  // tangent is not defined.
  bool end_at_known_pitchfork(Node& a, const Node& b, Node& end) {
    if (a.symmetry_gap.size() == 0 || b.symmetry_gap.size() != a.symmetry_gap.size()) return false;
    const double gap_aa = a.symmetry_gap.squaredNorm(), gap_ab = a.symmetry_gap.dot(b.symmetry_gap);
    // Crossed (the gap turned), or arrived (b ten times closer to the set than a: its tangent,
    // near the singular point, can no longer be trusted to say whether the parameter turned).
    const bool crossed = gap_ab < 0.0, arrived = b.symmetry_gap.squaredNorm() < 1e-2 * gap_aa;
    if (!(gap_aa > 0.0) || !(crossed || arrived)) return false;
    // The chord's point where the gap, projected on a's, vanishes: the pitchfork to O(step^2).
    const double f = gap_aa / (gap_aa - gap_ab);
    Eigen::VectorXd chord(N + 1);
    chord << b.point.u - a.point.u, b.lambda - a.lambda;
    Eigen::VectorXd crossing(N + 1);
    crossing << a.point.u + f * chord.head(N), a.lambda + f * chord[N];
    for (const SpecialPoint& pitchfork : symmetric_pitchforks) {
      const CollocationSystem& half = *pitchfork.point.system;
      Eigen::VectorXd offset(N + 1);
      offset << half.transfer(pitchfork.point.u, *system) - crossing.head(N), pitchfork.point.p[k] - crossing[N];
      if (norm(offset) > 0.25 * norm(chord)) continue;
      auto full = std::make_shared<CollocationSystem>(model, doubled_mesh(half.mesh()), OrbitSymmetry::none);
      if (!move_node(full, a)) return false;
      const Eigen::VectorXd u = half.transfer(pitchfork.point.u, *full);
      const double lambda = pitchfork.point.p[k];
      Eigen::VectorXd difference(N + 1);
      difference << u - a.point.u, lambda - a.lambda;
      end = make_node(u, lambda, a.point.tangent, 0, weighted(a.point.tangent).dot(difference));
      end.tests.fold = end.tests.branch = end.tests.doubling = end.tests.pair_distance = kNaN;
      end.tests.extrema.assign(end.tests.extrema.size(), kNaN);
      for (double& zero : end.tests.zeros)
        if (std::abs(zero) <= 1e-9 * (1.0 + std::abs(end.point.measures.get("period")))) zero = kNaN;
      return true;
    }
    return false;
  }

  // The test functions at a point (docs/theory.md section 7); with `only`, just that one (the others NaN).
  TestValues evaluate_tests(const BranchPoint& point, const Detection* only = nullptr) const {
    auto wanted = [&](Detection::Test test) { return !only || only->test == test; };
    TestValues t;
    t.fold = point.tangent[N];
    const bool half = system->symmetry() == OrbitSymmetry::half_period;
    if (wanted(Detection::branch) || wanted(Detection::doubling) || wanted(Detection::torus)) {
      const Eigen::VectorXcd mu = half ? point.half_map_eigenvalues : point.multipliers.values;
      std::complex<double> plus(1.0), minus(1.0);
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < mu.size(); ++i) {
        plus *= 1.0 + mu[i];
        minus *= 1.0 - mu[i];
        if (std::abs(mu[i].imag()) > 1e-9 * std::max(1.0, std::abs(mu[i])) && mu[i].imag() > 0) {
          const double dist = std::abs(mu[i]) - 1.0;
          if (dist > 0) ++t.unstable_pairs;
          if (std::abs(dist) < std::abs(nearest)) {
            nearest = dist;
            t.pair_angle = std::arg(mu[i]);
          }
        }
      }
      t.pair_distance = std::isfinite(nearest) ? nearest : kNaN;
      if (half) {
        t.branch = plus.real();
      } else {
        t.branch = minus.real();
        t.doubling = plus.real();
      }
    }
    t.zeros.assign(settings.zero_observables.size(), kNaN);
    if (wanted(Detection::zero))
      for (size_t i = 0; i < settings.zero_observables.size(); ++i)
        if (point.measures.has(settings.zero_observables[i])) t.zeros[i] = point.measures.get(settings.zero_observables[i]);
    // d(observable)/d(arclength) along the tangent, by central differences in the tangent
    // direction. The located extremum moves by f''' eps^2 / (6 f'') in arclength, round-off by
    // ~1e-13 |f| / eps: with eps = 1e-3 that was 3e-7..6e-6 relative in the parameter (case 4,
    // Fig. 5, case 7), with 3e-5 both are below 1e-8. The two orbits serve every observable.
    t.extrema.assign(settings.extremum_observables.size(), kNaN);
    if (wanted(Detection::extremum) && !settings.extremum_observables.empty()) {
      const double eps = kExtremumStep;
      const OrbitMeasures ahead = measures_along_tangent(point, eps), behind = measures_along_tangent(point, -eps);
      for (size_t i = 0; i < settings.extremum_observables.size(); ++i) {
        const std::string& name = settings.extremum_observables[i];
        if (ahead.has(name)) t.extrema[i] = (ahead.get(name) - behind.get(name)) / (2.0 * eps);
      }
    }
    return t;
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

std::vector<SettingsViolation> ContinuationSettings::validate() const {
  std::vector<SettingsViolation> out;
  auto check = [&](bool ok, const char* field, std::string problem) {
    if (!ok) out.push_back({field, std::move(problem)});
  };
  auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
  };
  check(!parameter.empty(), "parameter", "names no parameter");
  check(lower < upper, "lower", "the range is empty: lower (" + text(lower) + ") must be below upper (" + text(upper) + ")");
  check(!log_scale || lower > 0, "log_scale", "a log scale needs a positive range (lower " + text(lower) + ")");
  check(direction == 1 || direction == -1, "direction", "is +1 or -1, not " + std::to_string(direction));
  check(ds_min > 0, "ds_min", "must be positive, not " + text(ds_min));
  check(ds_min <= ds && ds <= ds_max, "ds",
        "needs min <= initial <= max (min " + text(ds_min) + ", max " + text(ds_max) + ")");
  check(max_points >= 2, "max_points", "must be at least 2, not " + std::to_string(max_points));
  check(newton_tolerance > 0, "newton_tolerance", "must be positive, not " + text(newton_tolerance));
  check(newton_max_iterations >= 1, "newton_max_iterations", "must be at least 1");
  check(locate_tolerance > 0, "locate_tolerance", "must be positive, not " + text(locate_tolerance));
  check(stability_tolerance >= 0, "stability_tolerance", "must not be negative");
  check(adapt_mesh_every >= 0, "adapt_mesh_every", "must not be negative (0: never)");
  check(mesh_tolerance >= 0, "mesh_tolerance", "must not be negative (0: NTST fixed)");
  check(max_ntst >= 2, "max_ntst", "must be at least 2, not " + std::to_string(max_ntst));
  check(threads >= 0, "threads", "must not be negative (0: all cores), not " + std::to_string(threads));
  check(switch_step > 0, "switch_step", "must be positive, not " + text(switch_step));
  check(linear_solver == "condensation" || linear_solver == "klu" || linear_solver == "umfpack", "linear_solver",
        "is one of condensation, klu, umfpack, not '" + linear_solver + "'");
  return out;
}

ContinuationRun::ContinuationRun(const Model& model, Eigen::VectorXd parameters, ContinuationSettings settings,
                                 StepCallback callback)
    : model_(model), parameters_(std::move(parameters)), settings_(std::move(settings)),
      callback_(std::move(callback)) {
  if (auto violations = settings_.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  free_index_ = model_.parameter_index(settings_.parameter);
  if (settings_.log_scale && !(parameters_[free_index_] > 0.0))
    throw Error("continuation in log scale needs a positive '" + settings_.parameter + "'");
  impl_ = std::make_unique<Impl>(model_, settings_, free_index_, parameters_);
}

ContinuationRun::~ContinuationRun() = default;

bool ContinuationRun::interrupted() const { return settings_.interrupt && settings_.interrupt->load(); }

// A branch that has ended, whatever the reason: its last point labelled "end" (unless it is a
// labelled point already), and the callback told once.
static void finish_branch(Branch& branch, int& next_label, const StepCallback& callback) {
  if (!branch.points.empty() && branch.points.back().label == 0) {
    branch.points.back().label = next_label++;
    branch.points.back().label_type = "end";
  }
  if (callback) {
    StepReport r;
    r.branch = branch.id;
    r.finished = &branch;
    callback(r);
  }
}

// Traces one branch. `start_tangent` set means the start is a branch point (no correction there,
// no detection on the first step) and the first step follows that tangent.
// One branch, traced step by step (BifurcationKit's PALC iterator, in parts): the stepper
// (advance: predictor, corrector, step halving; control_step), the branch ends (branch_end),
// the events between two points (detect_special_points, add_user_points, located by locate and
// solve_at; stored by store_special_points) and the mesh (adapt_mesh_if_due).
class BranchTracer {
 public:
  BranchTracer(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch, int& next_label,
               const StepCallback& callback, const std::atomic<bool>* interrupt)
      : impl_(impl),
        settings_(settings),
        branch_(branch),
        next_label_(next_label),
        callback_(callback),
        interrupt_(interrupt),
        N_(impl.N) {}

  void trace(const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent, double first_step) {
    if (!start(u0, lambda0, start_tangent)) return;
    ds_ = first_step > 0 ? first_step : settings_.ds;
    skip_detection_ = start_tangent != nullptr;
    for (int step = 1; step < settings_.max_points; ++step) {
      if (interrupt_ && interrupt_->load()) {
        set_stop(branch_, StopReason::interrupted, "interrupted");
        break;
      }
      Node current;
      int its = -1;
      if (!advance(current, its)) break;
      const bool at_end = branch_end(current);
      std::vector<std::pair<double, Node>> found;  // (arclength from previous, node)
      std::vector<SpecialPoint> specials;
      if (settings_.detect_bifurcations && !skip_detection_) detect_special_points(current, found, specials);
      skip_detection_ = false;
      add_user_points(current, found, specials);
      if (store_special_points(found, specials, step)) break;
      if (at_end) {
        current.point.label = next_label_++;
        current.point.label_type = "end";
      }
      branch_.points.push_back(current.point);
      report(current, step, ds_, nullptr);
      if (at_end) break;
      control_step(its);
      tangent_ = current.point.tangent;
      previous_ = std::move(current);
      adapt_mesh_if_due();
      if (step + 1 >= settings_.max_points)
        set_stop(branch_, StopReason::max_points, "reached the maximum number of points");
    }
    if (branch_.stop == StopReason::none)
      set_stop(branch_, StopReason::max_points, "reached the maximum number of points");
    finish_branch(branch_, next_label_, callback_);
  }

 private:
  // The first point: corrected at the start parameter (its tangent from the natural
  // parametrisation), or given with its tangent (a branch switched onto). False: no start.
  bool start(const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent) {
    Eigen::VectorXd u = u0;
    double lambda = lambda0;
    impl_.set_scale(lambda);
    int iterations = 0;
    if (!start_tangent) {
      Eigen::VectorXd natural = Eigen::VectorXd::Zero(N_ + 1);
      natural[N_] = 1.0;
      iterations = impl_.correct(u, lambda, natural, lambda, 4 * settings_.newton_max_iterations);
      if (iterations < 0) {
        set_stop(branch_, StopReason::start_not_converged,
                 "the start orbit did not converge (Newton failed at the start parameter)");
        return false;
      }
      Eigen::VectorXd reference = Eigen::VectorXd::Zero(N_ + 1);
      reference[N_] = settings_.direction >= 0 ? 1.0 : -1.0;
      if (!impl_.tangent(u, lambda, reference, tangent_)) {
        set_stop(branch_, StopReason::singular_start, "singular Jacobian at the start point");
        return false;
      }
    } else {
      tangent_ = *start_tangent / impl_.norm(*start_tangent);
    }

    previous_ = impl_.make_node(u, lambda, tangent_, iterations, 0.0);
    previous_.point.label = next_label_++;
    previous_.point.label_type = "start";
    branch_.points.push_back(previous_.point);
    report(previous_, 0, 0.0, nullptr);
    return true;
  }

  // The stepper: tangent predictor, pseudo-arclength corrector, the step halved on failure
  // down to ds_min (then the branch ends with that reason: false).
  bool advance(Node& current, int& its) {
    // The norm's parameter weight follows the parameter (log scale), so the tangent is
    // renormalised in this step's norm.
    impl_.set_scale(previous_.lambda);
    tangent_ /= impl_.norm(tangent_);
    Eigen::VectorXd next_u;
    double next_lambda = 0.0;
    Eigen::VectorXd next_tangent;
    while (true) {
      next_u = previous_.point.u + ds_ * tangent_.head(N_);
      next_lambda = previous_.lambda + ds_ * tangent_[N_];
      const Eigen::VectorXd border = impl_.weighted(tangent_);
      const double c = border.head(N_).dot(next_u) + border[N_] * next_lambda;
      its = impl_.correct(next_u, next_lambda, border, c);
      bool ok = its >= 0 && impl_.tangent(next_u, next_lambda, tangent_, next_tangent, true);
      // A tangent that turns sharply means the corrector jumped: take a smaller step.
      if (ok && impl_.weighted(tangent_).dot(next_tangent) < 0.9 && ds_ > settings_.ds_min * 4) ok = false;
      if (ok) break;
      ds_ *= 0.5;
      if (ds_ < settings_.ds_min) {
        char where[128];
        std::snprintf(where, sizeof where, "ds_min = %g at %s = %.10g", settings_.ds_min, settings_.parameter.c_str(),
                      previous_.lambda);
        set_stop(branch_, StopReason::step_below_minimum,
                 std::string("Newton did not converge even with the minimum step ") + where +
                     (impl_.last_failure.empty() ? "" : " (last failure: " + impl_.last_failure + ")"));
        return false;
      }
    }

    current = impl_.make_node(next_u, next_lambda, next_tangent, its, ds_);
    return true;
  }

  // Step control: grow after easy corrections, shrink after hard ones.
  void control_step(int its) {
    if (its <= 3)
      ds_ = std::min(ds_ * 1.5, settings_.ds_max);
    else if (its >= 6)
      ds_ = std::max(ds_ * 0.6, settings_.ds_min);
  }

  // Where the branch ends on this step: on a known pitchfork (an asymmetric branch reaching
  // the symmetric one) or on a bound of the range, with current moved onto that end exactly.
  bool branch_end(Node& current) {
    bool at_end = false;
    Node pitchfork_end;
    if (!skip_detection_ && impl_.end_at_known_pitchfork(previous_, current, pitchfork_end)) {
      N_ = impl_.N;  // the end's mesh
      current = std::move(pitchfork_end);
      at_end = true;
      set_stop(branch_, StopReason::meets_symmetric_branch,
               "reached the symmetric branch at a pitchfork (" + settings_.parameter + " = " +
                   std::to_string(current.lambda) + ")");
    } else if (!in_range(current.lambda)) {
      const double bound = current.lambda > settings_.upper ? settings_.upper : settings_.lower;
      Node end;
      if (solve_at(previous_, current, bound, end)) current = end;
      at_end = true;
      set_stop(branch_, StopReason::range_end,
               std::string("reached the ") + (bound == settings_.upper ? "upper" : "lower") + " bound of " +
                   settings_.parameter);
    } else if (!skip_detection_ && closes_modulo_angles(current)) {
      at_end = true;
    }

    return at_end;
  }

  // The events between previous and current: sign changes of the test functions (fold,
  // branch point or pitchfork, period doubling, torus, zeros and extrema of measures), each
  // located on the arclength (docs/theory.md section 7).
  void detect_special_points(const Node& current, std::vector<std::pair<double, Node>>& found,
                             std::vector<SpecialPoint>& specials) {
    const bool half = impl_.system->symmetry() == OrbitSymmetry::half_period;
    std::vector<Detection> checks;
    const bool fold = sign_change(previous_.tests.fold, current.tests.fold);
    if (fold) checks.push_back({SpecialPointType::fold, "", -1, Detection::fold});
    if (!fold && sign_change(previous_.tests.branch, current.tests.branch))
      checks.push_back(
          {half ? SpecialPointType::pitchfork : SpecialPointType::branch_point, "", -1, Detection::branch});
    if (!half && sign_change(previous_.tests.doubling, current.tests.doubling))
      checks.push_back({SpecialPointType::period_doubling, "", -1, Detection::doubling});
    if (previous_.tests.unstable_pairs != current.tests.unstable_pairs &&
        std::isfinite(previous_.tests.pair_distance) && std::isfinite(current.tests.pair_distance))
      checks.push_back({SpecialPointType::torus, "", -1, Detection::torus});
    for (size_t i = 0; i < settings_.zero_observables.size(); ++i) {
      const double a = previous_.tests.zeros[i], b = current.tests.zeros[i];
      // On a symmetric branch some observables vanish identically: ignore round-off noise.
      // Beyond that, an observable at the rounding level of the orbit is zero (rounding_level).
      const double noise = std::max(1e-9 * (1.0 + std::abs(previous_.point.measures.get("period"))),
                                    rounding_level(a, b, previous_.point.u, current.point.u));
      if (sign_change(a, b) && (std::abs(a) > noise || std::abs(b) > noise))
        checks.push_back(
            {SpecialPointType::zero, settings_.zero_observables[i], static_cast<int>(i), Detection::zero});
    }
    for (size_t i = 0; i < settings_.extremum_observables.size(); ++i) {
      const double a = previous_.tests.extrema[i], b = current.tests.extrema[i];
      if (!sign_change(a, b)) continue;
      const std::string& name = settings_.extremum_observables[i];
      if (previous_.point.measures.has(name) && current.point.measures.has(name)) {
        const double fa = previous_.point.measures.get(name), fb = current.point.measures.get(name);
        const double noise = rounding_level(fa, fb, previous_.point.u, current.point.u);
        const bool f_is_noise = std::max(std::abs(fa), std::abs(fb)) <= noise;
        const bool slope_is_noise = kExtremumStep * std::max(std::abs(a), std::abs(b)) <= noise;
        if (f_is_noise || slope_is_noise) continue;
      }
      checks.push_back({SpecialPointType::extremum, name, static_cast<int>(i), Detection::extremum});
    }
    const double sigma_b =
        impl_.weighted(previous_.point.tangent)
            .dot((Eigen::VectorXd(N_ + 1) << current.point.u - previous_.point.u, current.lambda - previous_.lambda)
                     .finished());
    for (const auto& det : checks) {
      Node located;
      if (!locate(previous_, current, sigma_b, det, located)) continue;
      // A zero or extremum found on a range end (d = 0 at psi = 0, say) is that end.
      const double at_bound =
          std::min(std::abs(located.lambda - settings_.lower), std::abs(located.lambda - settings_.upper));
      if ((det.type == SpecialPointType::zero || det.type == SpecialPointType::extremum) &&
          at_bound < 10 * settings_.locate_tolerance)
        continue;
      SpecialPoint sp;
      sp.type = det.type;
      sp.observable = det.observable;
      sp.branch = branch_.id;
      sp.stable_before = previous_.point.stable;
      sp.stable_after = current.point.stable;
      if (det.type == SpecialPointType::torus && half && std::isfinite(located.tests.pair_angle) &&
          std::abs(std::abs(located.tests.pair_angle) - std::numbers::pi / 2) < 1e-2)
        sp.type = SpecialPointType::period_doubling;  // eig(DP) = +-i (docs/theory.md section 5)
      if (det.type == SpecialPointType::extremum) {
        const double v = located.point.measures.get(det.observable);
        const bool maximum = std::abs(v) >= std::abs(previous_.point.measures.get(det.observable)) &&
                             std::abs(v) >= std::abs(current.point.measures.get(det.observable));
        sp.note = std::string(maximum ? "maximum" : "minimum") + " of |" + det.observable + "|";
      }
      // Located to 1e-8 in the parameter, a point of the parabola lambda - lambda* ~ eps^2 of a
      // pitchfork is within ~1e-4 of the symmetric set; a genuine asymmetric fold is O(1) away.
      const double located_asymmetry = half ? 0.0 : asymmetry(*impl_.system, located.point.u);
      if (!half && det.type == SpecialPointType::zero && located_asymmetry < kSymmetricSet)
        continue;  // an observable that vanishes on symmetric orbits, crossing zero at a pitchfork
      if (!half && (det.type == SpecialPointType::fold || det.type == SpecialPointType::branch_point) &&
          located_asymmetry < kSymmetricSet) {
        // An asymmetric branch that folds onto the symmetric set meets the symmetric branch
        // at its pitchfork: the branch is complete (beyond it lies the mirror image).
        sp.note = "the branch meets the symmetric branch here (pitchfork)";
        sp.meets_symmetric_branch = true;
      }
      sp.point = located.point;
      found.emplace_back(located.point.step, located);
      specials.push_back(std::move(sp));
    }
  }

  void add_user_points(const Node& current, std::vector<std::pair<double, Node>>& found,
                       std::vector<SpecialPoint>& specials) {
    // User points (AUTO's UZ): exact parameter values crossed by this step.
    for (double value : settings_.user_points) {
      if ((value - previous_.lambda) * (value - current.lambda) < 0.0) {
        Node at;
        if (!solve_at(previous_, current, value, at)) continue;
        SpecialPoint sp;
        sp.type = SpecialPointType::user;
        sp.branch = branch_.id;
        sp.stable_before = sp.stable_after = at.point.stable;
        sp.point = at.point;
        const double sigma =
            impl_.weighted(previous_.point.tangent)
                .dot((Eigen::VectorXd(N_ + 1) << at.point.u - previous_.point.u, at.lambda - previous_.lambda)
                         .finished());
        found.emplace_back(sigma, at);
        specials.push_back(std::move(sp));
      }
    }
  }

  // Stores the located points in arclength order (those beyond an end on the symmetric branch
  // dropped); true when the branch ended there.
  bool store_special_points(std::vector<std::pair<double, Node>>& found, std::vector<SpecialPoint>& specials,
                            int step) {
    std::vector<size_t> order(found.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return found[a].first < found[b].first; });
    bool stop_here = false;
    double end_sigma = std::numeric_limits<double>::infinity();  // where the branch meets the symmetric one
    for (size_t i = 0; i < specials.size(); ++i)
      if (specials[i].meets_symmetric_branch) end_sigma = std::min(end_sigma, found[i].first);
    for (size_t i : order) {
      SpecialPoint& sp = specials[i];
      if (found[i].first > end_sigma || (found[i].first == end_sigma && !sp.meets_symmetric_branch))
        continue;  // beyond the end of the branch
      sp.label = next_label_++;
      sp.point.label = sp.label;
      sp.point.label_type = to_string(sp.type);
      sp.index = static_cast<int>(branch_.points.size());
      if (sp.meets_symmetric_branch) {
        // Not a special point of its own: the pitchfork is already on the symmetric branch.
        sp.point.label_type = "end";
        branch_.points.push_back(sp.point);
        stop_here = true;
        set_stop(branch_, StopReason::meets_symmetric_branch,
                 "reached the symmetric branch at a pitchfork (" + settings_.parameter + " = " +
                     std::to_string(sp.point.p[impl_.k]) + ")");
        break;
      }
      branch_.points.push_back(sp.point);
      branch_.special_points.push_back(sp);
      report(found[i].second, step, ds_, &branch_.special_points.back());
    }
    return stop_here;
  }

  void adapt_mesh_if_due() {
    // The mesh: NTST grows where the estimated error exceeds the tolerance, an uneven mesh is
    // redistributed; the point is re-solved on the new mesh (else the old one is kept).
    if (settings_.adapt_mesh_every > 0 && ++accepted_since_adapt_ >= settings_.adapt_mesh_every) {
      accepted_since_adapt_ = 0;
      const int ntst = impl_.mesh_intervals_needed(previous_.point.u);
      if (ntst > 0) {
        auto adapted = std::make_shared<CollocationSystem>(
            impl_.model, adapt_mesh(*impl_.system, previous_.point.u, ntst), impl_.system->symmetry(),
            impl_.system->winding());
        previous_.point.tangent = tangent_;
        if (impl_.move_node(adapted, previous_)) {
          tangent_ = previous_.point.tangent;
          N_ = impl_.N;
        }
      }
    }
  }

  // Solves at a fixed parameter value between two nodes (user points, range ends).
  bool solve_at(const Node& a, const Node& b, double value, Node& out) {
    const double f = (value - a.lambda) / (b.lambda - a.lambda);
    Eigen::VectorXd uu = a.point.u + f * (b.point.u - a.point.u);
    double ll = value;
    Eigen::VectorXd natural = Eigen::VectorXd::Zero(N_ + 1);
    natural[N_] = 1.0;
    impl_.set_scale(a.lambda);
    const int its = impl_.correct(uu, ll, natural, value);
    if (its < 0) return false;
    Eigen::VectorXd t;
    if (!impl_.tangent(uu, ll, a.point.tangent, t)) t = a.point.tangent;
    out = impl_.make_node(uu, ll, t, its, 0.0);
    return true;
  }

  // Locates a zero of a test between nodes a and b (arclength sigma_b apart) by the Illinois
  // variant of regula falsi on the arclength from a, re-solving the orbit at each trial.
  bool locate(const Node& a, const Node& b, double sigma_b, const Detection& det, Node& out) {
    double lo = 0.0, hi = sigma_b;
    double f_lo = test_value(a.tests, det), f_hi = test_value(b.tests, det);
    double lambda_lo = a.lambda, lambda_hi = b.lambda;
    const Eigen::VectorXd border = impl_.weighted(a.point.tangent);
    const double c0 = border.head(N_).dot(a.point.u) + border[N_] * a.lambda;
    int side = 0;
    bool found = false;
    double best = std::numeric_limits<double>::infinity();  // |test| of the point kept in out
    int failures = 0;
    for (int it = 0; it < 80; ++it) {
      double sigma = lo - f_lo * (hi - lo) / (f_hi - f_lo);
      if (!std::isfinite(sigma) || sigma <= lo || sigma >= hi || it % 4 == 3) sigma = 0.5 * (lo + hi);
      if (failures > 0) sigma = lo + std::pow(0.5, failures) * (hi - lo);
      // Guess by interpolating the bracket's ends; near a branch point, where the chord leaves
      // the branch, by the tangent predictor from a instead.
      const double f = sigma / sigma_b;
      Eigen::VectorXd uu = a.point.u + f * (b.point.u - a.point.u);
      double ll = a.lambda + f * (b.lambda - a.lambda);
      int its = impl_.correct(uu, ll, border, c0 + sigma);
      if (its < 0) {
        uu = a.point.u + sigma * a.point.tangent.head(N_);
        ll = a.lambda + sigma * a.point.tangent[N_];
        its = impl_.correct(uu, ll, border, c0 + sigma);
      }
      if (its < 0) {
        if (++failures > 6) break;
        continue;
      }
      failures = 0;
      Eigen::VectorXd t;
      if (!impl_.tangent(uu, ll, a.point.tangent, t)) break;
      Node trial = impl_.make_node(uu, ll, t, its, sigma, &det);
      const double value = test_value(trial.tests, det);
      if (!std::isfinite(value)) break;
      if (std::abs(value) < best) {
        best = std::abs(value);
        out = std::move(trial);
        found = true;
      }
      if (value == 0.0) break;
      if ((value < 0) == (f_lo < 0)) {
        lo = sigma;
        f_lo = value;
        lambda_lo = ll;
        if (side == -1) f_hi *= 0.5;
        side = -1;
      } else {
        hi = sigma;
        f_hi = value;
        lambda_hi = ll;
        if (side == +1) f_lo *= 0.5;
        side = +1;
      }
      // Located when the bracket is narrow in the parameter (the tolerance is stated in the
      // parameter; at a fold the parameter is flat, and the orbit there ill-determined).
      if (std::abs(lambda_hi - lambda_lo) < settings_.locate_tolerance && hi - lo < 1e-2 * sigma_b) break;
      if ((hi - lo) * impl_.parameter_scale(ll) < 1e-3 * settings_.locate_tolerance) break;
    }
    // The trials computed only the located test; the point kept gets everything.
    if (found)
      out = impl_.make_node(out.point.u, out.lambda, out.point.tangent, out.point.newton_iterations, out.point.step);
    return found;
  }

  void report(const Node& node, int step, double ds, const SpecialPoint* special) {
    if (!callback_) return;
    StepReport r;
    r.branch = branch_.id;
    r.step = step;
    r.parameter = node.lambda;
    r.norm = orbit_norm(*impl_.system, node.point.u);
    r.ds = ds;
    r.newton_iterations = node.point.newton_iterations;
    r.max_multiplier = node.point.multipliers.largest_modulus();
    r.stable = node.point.stable;
    r.special = special;
    r.finished = nullptr;
    callback_(r);
  }

  bool in_range(double l) const { return l >= settings_.lower && l <= settings_.upper; }

  // True (and the stop set) when the branch has come back to its start shifted by m_i P_i in
  // angle state i (docs/theory.md section 12): z and z + P_i e_i are one orbit, so in the lift the
  // branch would repeat itself for ever, shifted lap by lap. The shift m is the drift of the
  // states' means since the start, rounded; the branch has closed when the chord from the previous
  // point to this one passes within a fifth of its length of the shifted start (continuation norm).
  bool closes_modulo_angles(const Node& current) {
    const std::vector<AngleState>& angles = impl_.model.angle_states();
    if (angles.empty() || branch_.points.empty()) return false;
    const BranchPoint& first = branch_.points.front();
    const Eigen::VectorXd& mean_now = current.point.measures.mean_state;
    const Eigen::VectorXd& mean_start = first.measures.mean_state;
    if (mean_now.size() != mean_start.size() || mean_now.size() == 0) return false;
    const CollocationSystem& system = *current.point.system;
    const int n = system.state_dimension();
    Eigen::VectorXd shift = Eigen::VectorXd::Zero(n);
    for (const AngleState& a : angles) shift[a.state] = std::round((mean_now[a.state] - mean_start[a.state]) / a.period) * a.period;
    if (!(shift.array() != 0.0).any()) return false;
    if (shifted_start_system_ != current.point.system) {  // the start on this mesh (once per mesh)
      start_on_mesh_ = first.system->transfer(first.u, system);
      shifted_start_system_ = current.point.system;
    }
    const int N = system.size();
    if (previous_.point.u.size() != N) return false;
    Eigen::VectorXd target(N + 1), chord(N + 1), from_previous(N + 1);
    for (int q = 0; q < N; q += n) target.segment(q, n) = start_on_mesh_.segment(q, n) + shift;
    target[N] = first.p[impl_.k];
    chord << current.point.u - previous_.point.u, current.lambda - previous_.lambda;
    from_previous << target.head(N) - previous_.point.u, target[N] - previous_.lambda;
    const double length2 = impl_.weighted(chord).dot(chord);
    if (!(length2 > 0.0)) return false;
    const double along = impl_.weighted(chord).dot(from_previous) / length2;
    const Eigen::VectorXd off = from_previous - along * chord;
    if (along < -0.2 || along > 1.2 || impl_.norm(off) > 0.2 * std::sqrt(length2)) return false;
    std::string by;
    for (const AngleState& a : angles)
      if (shift[a.state] != 0.0) {
        char text[96];
        std::snprintf(text, sizeof text, "%s%+g x %g in %s", by.empty() ? "" : ", ", shift[a.state] / a.period,
                      a.period, impl_.model.state_names()[static_cast<size_t>(a.state)].c_str());
        by += text;
      }
    char where[128];
    std::snprintf(where, sizeof where, " (%s = %.10g)", settings_.parameter.c_str(), current.lambda);
    set_stop(branch_, StopReason::closes_modulo_2pi,
             "the branch closes modulo 2 pi: back at its start orbit shifted by " + by + where);
    return true;
  }

  ContinuationRun::Impl& impl_;
  const ContinuationSettings& settings_;
  Branch& branch_;
  int& next_label_;
  const StepCallback& callback_;
  const std::atomic<bool>* interrupt_;
  int N_;  // unknowns of the current mesh (NTST may grow)
  Node previous_;
  Eigen::VectorXd tangent_;
  double ds_ = 0.0;
  bool skip_detection_ = false;
  // closes_modulo_angles: the branch's first orbit transferred to the mesh of start_on_mesh_'s system.
  std::shared_ptr<const CollocationSystem> shifted_start_system_;
  Eigen::VectorXd start_on_mesh_;
  int accepted_since_adapt_ = 0;
};

static void trace_branch(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch,
                         const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent,
                         int& next_label, const StepCallback& callback, const std::atomic<bool>* interrupt,
                         double first_step) {
  BranchTracer(impl, settings, branch, next_label, callback, interrupt).trace(u0, lambda0, start_tangent, first_step);
}

// trace_branch, with an error it does not handle itself (a model that cannot be evaluated
// outside the corrector: observables, multipliers) ending the branch like a numerical stop:
// the points so far stand and the reason is stated (never lose a branch to one error).
static void trace_branch_or_stop(ContinuationRun::Impl& impl, const ContinuationSettings& settings, Branch& branch,
                                 const Eigen::VectorXd& u0, double lambda0, const Eigen::VectorXd* start_tangent,
                                 int& next_label, const StepCallback& callback, const std::atomic<bool>* interrupt,
                                 double first_step) {
  try {
    trace_branch(impl, settings, branch, u0, lambda0, start_tangent, next_label, callback, interrupt, first_step);
  } catch (const Error& e) {
    set_stop(branch, StopReason::error, std::string("stopped by an error: ") + e.what());
    finish_branch(branch, next_label, callback);
  }
}

Branch& ContinuationRun::trace(std::shared_ptr<const CollocationSystem> system, const Eigen::VectorXd& u0,
                               int direction) {
  Branch branch;
  ContinuationSettings settings = settings_;
  if (direction != 0) settings.direction = direction;
  branch.id = static_cast<int>(branches_.size()) + 1;
  branch.symmetry = system->symmetry();
  branch.parameter = settings_.parameter;
  impl_->use(std::move(system));
  trace_branch_or_stop(*impl_, settings, branch, u0, parameters_[free_index_], nullptr, next_label_, callback_,
                       settings_.interrupt, 0.0);
  if (branch.symmetry == OrbitSymmetry::half_period)
    for (const SpecialPoint& sp : branch.special_points)
      if (sp.type == SpecialPointType::pitchfork) add_known_pitchfork(sp);
  branches_.push_back(std::move(branch));
  return branches_.back();
}

void ContinuationRun::add_known_pitchfork(const SpecialPoint& pitchfork) {
  if (!pitchfork.point.system || pitchfork.point.system->symmetry() != OrbitSymmetry::half_period)
    throw Error("a known pitchfork must lie on a symmetric (half-period) branch");
  impl_->symmetric_pitchforks.push_back(pitchfork);
}

std::vector<int> ContinuationRun::switch_at(const SpecialPoint& pitchfork) {
  if (pitchfork.type != SpecialPointType::pitchfork || !pitchfork.point.system ||
      pitchfork.point.system->symmetry() != OrbitSymmetry::half_period)
    throw Error("branch switching needs a pitchfork located on a symmetric (half-period) branch");
  const double lambda = pitchfork.point.p[free_index_];

  const auto& half = *pitchfork.point.system;
  auto full = std::make_shared<CollocationSystem>(model_, doubled_mesh(half.mesh()), OrbitSymmetry::none);
  const Eigen::VectorXd u_star = half.transfer(pitchfork.point.u, *full);
  Impl& impl = *impl_;
  impl.use(full);
  impl.set_scale(lambda);
  const int N = impl.N;

  // Null vector of J_u (the symmetry-breaking direction) by two steps of inverse iteration on
  // the naturally bordered Jacobian [J_u, J_lambda; e_N^T], singular along (phi, 0) only.
  Eigen::VectorXd natural = Eigen::VectorXd::Zero(N + 1);
  natural[N] = 1.0;
  if (!impl.factorize(u_star, lambda, natural)) throw NumericalError("singular Jacobian at the pitchfork");
  Eigen::VectorXd x = Eigen::VectorXd::Ones(N + 1);
  for (int i = 0; i < N; ++i) x[i] = std::sin(1.0 + i);  // generic start vector
  for (int it = 0; it < 3; ++it) {
    x = impl.solver->solve(x);
    x[N] = 0.0;
    x /= impl.norm(x);
  }
  Branch* parent = nullptr;
  for (auto& b : branches_)
    if (b.id == pitchfork.branch) parent = &b;

  // Criticality probe: one corrector step onto the new branch; the side it lands on, against
  // the side where the symmetric orbit is unstable, tells super- from subcritical.
  std::string criticality = "unknown";
  {
    Eigen::VectorXd uu = u_star + settings_.switch_step * x.head(N);
    double ll = lambda;
    const Eigen::VectorXd border = impl.weighted(x);
    const double c = border.head(N).dot(u_star) + border[N] * lambda + settings_.switch_step;
    if (impl.correct(uu, ll, border, c) >= 0 && pitchfork.stable_before && pitchfork.stable_after &&
        *pitchfork.stable_before != *pitchfork.stable_after) {
      // The symmetric orbit is unstable on the side of increasing arclength if stable_after is false.
      const double before = parent ? parent->points[std::max(0, pitchfork.index - 1)].p[free_index_] : lambda;
      const double unstable_side = *pitchfork.stable_after ? (before - lambda) : (lambda - before);
      criticality = (ll - lambda) * unstable_side > 0 ? "supercritical" : "subcritical";
    }
  }
  if (parent)
    for (auto& sp : parent->special_points)
      if (sp.label == pitchfork.label) sp.criticality = criticality;

  // An asymmetric branch that already ended on this pitchfork covers it.
  for (const auto& b : branches_)
    if (b.symmetry == OrbitSymmetry::none && !b.points.empty() &&
        std::abs(b.points.back().p[free_index_] - lambda) < 1e-6 * std::max(1.0, std::abs(lambda)) &&
        b.stop == StopReason::meets_symmetric_branch)
      return {};

  std::vector<int> ids;
  for (int sign : {+1, -1}) {
    Branch branch;
    branch.id = static_cast<int>(branches_.size()) + 1;
    branch.symmetry = OrbitSymmetry::none;
    branch.parameter = settings_.parameter;
    branch.parent = pitchfork.branch;
    branch.parent_label = pitchfork.label;
    impl.use(full);
    const Eigen::VectorXd t = sign * x;
    trace_branch_or_stop(impl, settings_, branch, u_star, lambda, &t, next_label_, callback_, settings_.interrupt,
                         settings_.switch_step);
    ids.push_back(branch.id);
    branches_.push_back(std::move(branch));
  }
  return ids;
}

}  // namespace swimcont

#include "continuation/branch_switching.hpp"

#include "continuation/corrector.hpp"
#include "continuation/stepper.hpp"

#include <cmath>
#include <memory>

namespace swimcont {

namespace detail {

// An asymmetric branch whose step a -> b crosses the symmetric set (the symmetry gap changes
// direction) next to a pitchfork already located on a symmetric branch ends on that
// pitchfork's orbit, exact on the doubled mesh of its half period (docs/theory.md section 8). Locating the
// crossing anew would be Newton at a singular point, where the two branches meet. On success
// a is moved onto that mesh (so that the step's zeros can still be located between a and the
// end) and `end` holds the pitchfork's orbit, its bifurcation and extremum tests blank: its
// tangent is not defined.
bool end_at_known_pitchfork(ContinuationRun::Impl& impl, PointState& a, const PointState& b, PointState& end) {
  if (a.symmetry_gap.size() == 0 || b.symmetry_gap.size() != a.symmetry_gap.size()) return false;
  const double gap_aa = a.symmetry_gap.squaredNorm(), gap_ab = a.symmetry_gap.dot(b.symmetry_gap);
  // Crossed (the gap turned), or arrived (b ten times closer to the set than a: its tangent,
  // near the singular point, can no longer be trusted to say whether the parameter turned).
  const bool crossed = gap_ab < 0.0, arrived = b.symmetry_gap.squaredNorm() < 1e-2 * gap_aa;
  if (!(gap_aa > 0.0) || !(crossed || arrived)) return false;
  // The chord's point where the gap, projected on a's, vanishes: the pitchfork to O(step^2).
  const double f = gap_aa / (gap_aa - gap_ab);
  const int N = impl.N;
  Eigen::VectorXd chord(N + 1);
  chord << b.point.u - a.point.u, b.lambda - a.lambda;
  Eigen::VectorXd crossing(N + 1);
  crossing << a.point.u + f * chord.head(N), a.lambda + f * chord[N];
  for (const SpecialPoint& pitchfork : impl.symmetric_pitchforks) {
    const CollocationSystem& half = *pitchfork.point.system;
    Eigen::VectorXd offset(N + 1);
    offset << half.transfer(pitchfork.point.u, *impl.system) - crossing.head(N), pitchfork.point.p[impl.k] - crossing[N];
    if (impl.norm(offset) > 0.25 * impl.norm(chord)) continue;
    auto full = std::make_shared<CollocationSystem>(impl.model, half.mesh().doubled(), OrbitSymmetry::none);
    if (!impl.move_node(full, a)) return false;
    const Eigen::VectorXd u = half.transfer(pitchfork.point.u, *full);
    const double lambda = pitchfork.point.p[impl.k];
    const int n = impl.N;  // the doubled mesh's
    Eigen::VectorXd difference(n + 1);
    difference << u - a.point.u, lambda - a.lambda;
    end = impl.make_node(u, lambda, a.point.tangent, 0, impl.weighted(a.point.tangent).dot(difference));
    blank_undefined_tests(end);
    return true;
  }
  return false;
}

// The sign of a null vector from inverse iteration follows the rounding of the nearly singular
// factorisation, so the two switched branches would come out in either order. Oriented here:
// the first branch is the one along which the mean of the first state it moves rises
// (docs/theory.md section 8), so branch numbers do not depend on the last digits of the
// pitchfork. Each state's mean over the period is a linear functional of the node values,
// sum_i w_i x_i over that state's nodes (the weights of the arclength inner product).
void orient_symmetry_breaking(const CollocationSystem& system, Eigen::VectorXd& x) {
  const int n = system.state_dimension();
  const Eigen::VectorXd& w = system.inner_product_weights();
  Eigen::VectorXd mean_change = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < w.size(); ++i) mean_change[i % n] += w[i] * x[i];
  const double largest = mean_change.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return;
  for (int k = 0; k < n; ++k)
    if (std::abs(mean_change[k]) > 1e-3 * largest) {
      if (mean_change[k] < 0.0) x = -x;
      return;
    }
}

}  // namespace detail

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
  auto full = std::make_shared<CollocationSystem>(model_, half.mesh().doubled(), OrbitSymmetry::none);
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
  detail::orient_symmetry_breaking(*full, x);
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
    trace_branch(impl, settings_, branch, {u_star, lambda, &t, settings_.switch_step}, next_label_, callback_);
    ids.push_back(branch.id);
    branches_.push_back(std::move(branch));
  }
  return ids;
}

}  // namespace swimcont

#include "continuation/test_functions.hpp"

#include "continuation/corrector.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace swimcont::detail {

TestInputs evaluate_test_inputs(const ContinuationRun::Impl& impl, const BranchPoint& point, const TestNeeds& needs) {
  const ContinuationSettings& settings = impl.settings;
  TestInputs t;
  t.fold = point.tangent[impl.N];
  const bool half = impl.system->symmetry() == OrbitSymmetry::half_period;
  if (needs.multipliers) {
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
  if (needs.measures)
    for (size_t i = 0; i < settings.zero_observables.size(); ++i)
      if (point.measures.has(settings.zero_observables[i])) t.zeros[i] = point.measures.get(settings.zero_observables[i]);
  // d(observable)/d(arclength) along the tangent, by central differences in the tangent
  // direction. The located extremum moves by f''' eps^2 / (6 f'') in arclength, round-off by
  // ~1e-13 |f| / eps: with eps = 1e-3 that was 3e-7..6e-6 relative in the parameter (case 4,
  // Fig. 5, case 7), with 3e-5 both are below 1e-8. The two orbits serve every observable.
  t.extrema.assign(settings.extremum_observables.size(), kNaN);
  if (needs.slopes && !settings.extremum_observables.empty()) {
    const double eps = kExtremumStep;
    const OrbitMeasures ahead = impl.measures_along_tangent(point, eps),
                        behind = impl.measures_along_tangent(point, -eps);
    for (size_t i = 0; i < settings.extremum_observables.size(); ++i) {
      const std::string& name = settings.extremum_observables[i];
      if (ahead.has(name)) t.extrema[i] = (ahead.get(name) - behind.get(name)) / (2.0 * eps);
    }
  }
  return t;
}

void blank_undefined_tests(PointState& end) {
  end.tests.fold = end.tests.branch = end.tests.doubling = end.tests.pair_distance = kNaN;
  end.tests.extrema.assign(end.tests.extrema.size(), kNaN);
  for (double& zero : end.tests.zeros)
    if (std::abs(zero) <= 1e-9 * (1.0 + std::abs(end.point.measures.get("period")))) zero = kNaN;
}

bool sign_change(double a, double b) {
  return std::isfinite(a) && std::isfinite(b) && a != 0.0 && b != 0.0 && (a < 0) != (b < 0);
}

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

// --- Location -----------------------------------------------------------------------------------

namespace {
// A trial's test value beyond this multiple of the larger end value is off the step's arc.
constexpr double kOffArc = 2.0;

// Arclength from a to b along a's tangent, in the continuation norm.
double arclength(const ContinuationRun::Impl& impl, const PointState& a, const PointState& b) {
  const int N = impl.N;
  return impl.weighted(a.point.tangent)
      .dot((Eigen::VectorXd(N + 1) << b.point.u - a.point.u, b.lambda - a.lambda).finished());
}
}  // namespace

std::optional<PointState> EventLocator::at_parameter(const PointState& a, const PointState& b, double value) {
  const int N = impl_.N;
  CorrectorCounts::Use& counted = corrector_counts().of(current_correction_use());
  counted.locations.fetch_add(1, std::memory_order_relaxed);
  counted.trials.fetch_add(1, std::memory_order_relaxed);
  const double f = (value - a.lambda) / (b.lambda - a.lambda);
  Eigen::VectorXd uu = a.point.u + f * (b.point.u - a.point.u);
  double ll = value;
  Eigen::VectorXd natural = Eigen::VectorXd::Zero(N + 1);
  natural[N] = 1.0;
  impl_.set_scale(a.lambda);
  const int its = impl_.correct(uu, ll, natural, value);
  if (its < 0) return std::nullopt;
  Eigen::VectorXd t;
  if (!impl_.tangent(uu, ll, a.point.tangent, t)) t = a.point.tangent;
  return impl_.make_node(uu, ll, t, its, 0.0);
}

std::optional<LocatedEvent> EventLocator::zero_of(const TestFunction& test, const StepContext& step) {
  const PointState &a = step.before, &b = step.after;
  const int N = impl_.N;
  const double sigma_b = arclength(impl_, a, b);
  const TestNeeds needs = test.needs();
  double lo = 0.0, hi = sigma_b;
  const double f_a = test.value(a), f_b = test.value(b);
  double f_lo = f_a, f_hi = f_b;
  double lambda_lo = a.lambda, lambda_hi = b.lambda;
  const Eigen::VectorXd border = impl_.weighted(a.point.tangent);
  const double c0 = border.head(N).dot(a.point.u) + border[N] * a.lambda;
  CorrectorCounts::Use& counted = corrector_counts().of(location_use(test.type()));
  counted.locations.fetch_add(1, std::memory_order_relaxed);
  int side = 0;
  std::optional<PointState> out;
  double best = std::numeric_limits<double>::infinity();  // |test| of the point kept in out
  int failures = 0;
  for (int it = 0; it < 80; ++it) {
    double sigma = lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (!std::isfinite(sigma) || sigma <= lo || sigma >= hi || it % 4 == 3) sigma = 0.5 * (lo + hi);
    if (failures > 0) sigma = lo + std::pow(0.5, failures) * (hi - lo);
    // Guess by interpolating the bracket's ends; near a branch point, where the chord leaves
    // the branch, by the tangent predictor from a instead.
    counted.trials.fetch_add(1, std::memory_order_relaxed);
    const double f = sigma / sigma_b;
    Eigen::VectorXd uu = a.point.u + f * (b.point.u - a.point.u);
    double ll = a.lambda + f * (b.lambda - a.lambda);
    int its = impl_.correct(uu, ll, border, c0 + sigma);
    if (its < 0) {
      uu = a.point.u + sigma * a.point.tangent.head(N);
      ll = a.lambda + sigma * a.point.tangent[N];
      its = impl_.correct(uu, ll, border, c0 + sigma);
    }
    if (its < 0) {
      if (++failures > 6) break;
      continue;
    }
    Eigen::VectorXd t;
    if (!impl_.tangent(uu, ll, a.point.tangent, t)) break;
    PointState trial = impl_.make_node(uu, ll, t, its, sigma, &needs);
    const double value = test.value(trial);
    if (!std::isfinite(value)) break;
    // A trial whose test value exceeds twice the step's ends' has left the step's arc (docs/theory.md
    // section 7): where the branch turns sharply, the hyperplane at sigma cuts it again elsewhere and the
    // corrector converges there (magnetic_b's folds, docs/benchmarks.md "Locating special
    // points"). A failed trial: keeping it as an end of the bracket stalls the location.
    if (std::abs(value) > kOffArc * std::max(std::abs(f_a), std::abs(f_b))) {
      if (++failures > 6) break;
      continue;
    }
    failures = 0;
    if (std::abs(value) < best) {
      best = std::abs(value);
      out = std::move(trial);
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
    if (std::abs(lambda_hi - lambda_lo) < step.settings.locate_tolerance && hi - lo < 1e-2 * sigma_b) break;
    if ((hi - lo) * impl_.parameter_scale(ll) < 1e-3 * step.settings.locate_tolerance) break;
  }
  if (!out) return std::nullopt;
  // The trials computed only the located test; the point kept gets everything.
  const PointState& kept = *out;
  LocatedEvent located{impl_.make_node(kept.point.u, kept.lambda, kept.point.tangent, kept.point.newton_iterations,
                                       kept.point.step),
                       0.0};
  located.sigma = located.point.point.step;
  return located;
}

// --- The test functions -------------------------------------------------------------------------

bool TestFunction::crossed(const StepContext& step) const {
  return sign_change(value(step.before), value(step.after));
}

std::optional<LocatedEvent> TestFunction::locate(EventLocator& locator, const StepContext& step) const {
  return locator.zero_of(*this, step);
}

std::optional<SpecialPoint> TestFunction::classify(const StepContext& step, const PointState& located) const {
  SpecialPoint sp;
  sp.type = type();
  sp.observable = observable();
  sp.branch = step.branch;
  sp.stable_before = step.before.point.stable;
  sp.stable_after = step.after.point.stable;
  sp.point = located.point;
  return sp;
}

namespace {

// Located to 1e-8 in the parameter, a point of the parabola lambda - lambda* ~ eps^2 of a
// pitchfork is within ~1e-4 of the symmetric set; a genuine asymmetric fold is O(1) away.
bool on_symmetric_set(const StepContext& step, const PointState& located) {
  return !step.half_period() && asymmetry(step.system, located.point.u) < kSymmetricSet;
}

// Where an asymmetric branch folds onto the symmetric set (a fold or branch point there), it
// meets the symmetric branch at its pitchfork: the branch is complete (beyond it lies the
// mirror image). Not a special point of its own: the end of the branch.
void mark_meeting_the_symmetric_branch(const StepContext& step, const PointState& located, SpecialPoint& sp) {
  if (!on_symmetric_set(step, located)) return;
  sp.note = "the branch meets the symmetric branch here (pitchfork)";
  sp.meets_symmetric_branch = true;
}

// A zero or extremum found on a range end (d = 0 at psi = 0, say) is that end.
bool on_range_end(const StepContext& step, const PointState& located) {
  const double at_bound = std::min(std::abs(located.lambda - step.settings.lower),
                                   std::abs(located.lambda - step.settings.upper));
  return at_bound < 10 * step.settings.locate_tolerance;
}

// Fold (limit point): the parameter component of the tangent changes sign.
class FoldTest final : public TestFunction {
 public:
  SpecialPointType type() const override { return SpecialPointType::fold; }
  TestNeeds needs() const override { return {}; }
  double value(const PointState& p) const override { return p.tests.fold; }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    auto sp = TestFunction::classify(step, located);
    mark_meeting_the_symmetric_branch(step, located, *sp);
    return sp;
  }
};

// Symmetric branch: det(I + DP), a pitchfork (docs/theory.md section 8); full branch:
// det(I - M), a branch point. A fold on the same step changes it too: the fold is what it is.
class BranchTest final : public TestFunction {
 public:
  explicit BranchTest(bool half) : half_(half) {}
  SpecialPointType type() const override {
    return half_ ? SpecialPointType::pitchfork : SpecialPointType::branch_point;
  }
  TestNeeds needs() const override { return {.multipliers = true}; }
  double value(const PointState& p) const override { return p.tests.branch; }
  bool crossed(const StepContext& step) const override {
    return !sign_change(step.before.tests.fold, step.after.tests.fold) && TestFunction::crossed(step);
  }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    auto sp = TestFunction::classify(step, located);
    mark_meeting_the_symmetric_branch(step, located, *sp);
    return sp;
  }

 private:
  bool half_;
};

// Period doubling of a full-period branch: det(I + M) (on a symmetric branch it is a torus
// test's pair at +-i, TorusTest).
class DoublingTest final : public TestFunction {
 public:
  SpecialPointType type() const override { return SpecialPointType::period_doubling; }
  TestNeeds needs() const override { return {.multipliers = true}; }
  double value(const PointState& p) const override { return p.tests.doubling; }
};

// Torus (Neimark-Sacker): a complex pair crosses the unit circle; located on |mu| - 1 of the
// pair nearest it. On a symmetric branch a pair of eig(DP) at +-i is a period doubling of the
// full period (docs/theory.md section 5).
class TorusTest final : public TestFunction {
 public:
  SpecialPointType type() const override { return SpecialPointType::torus; }
  TestNeeds needs() const override { return {.multipliers = true}; }
  double value(const PointState& p) const override { return p.tests.pair_distance; }
  bool crossed(const StepContext& step) const override {
    return step.before.tests.unstable_pairs != step.after.tests.unstable_pairs &&
           std::isfinite(step.before.tests.pair_distance) && std::isfinite(step.after.tests.pair_distance);
  }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    auto sp = TestFunction::classify(step, located);
    if (step.half_period() && std::isfinite(located.tests.pair_angle) &&
        std::abs(std::abs(located.tests.pair_angle) - std::numbers::pi / 2) < 1e-2)
      sp->type = SpecialPointType::period_doubling;  // eig(DP) = +-i (docs/theory.md section 5)
    return sp;
  }
};

// A zero of an observable (e.g. d: the swimmer turns round).
class ZeroTest final : public TestFunction {
 public:
  ZeroTest(std::string name, size_t index) : name_(std::move(name)), index_(index) {}
  SpecialPointType type() const override { return SpecialPointType::zero; }
  std::string observable() const override { return name_; }
  TestNeeds needs() const override { return {.measures = true}; }
  double value(const PointState& p) const override { return p.tests.zeros[index_]; }
  bool crossed(const StepContext& step) const override {
    const double a = value(step.before), b = value(step.after);
    // On a symmetric branch some observables vanish identically: ignore round-off noise.
    // Beyond that, an observable at the rounding level of the orbit is zero (rounding_level).
    const double noise = std::max(1e-9 * (1.0 + std::abs(step.before.point.measures.get("period"))),
                                  rounding_level(a, b, step.before.point.u, step.after.point.u));
    return sign_change(a, b) && (std::abs(a) > noise || std::abs(b) > noise);
  }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    if (on_range_end(step, located)) return std::nullopt;
    // An observable that vanishes on symmetric orbits, crossing zero at a pitchfork.
    if (on_symmetric_set(step, located)) return std::nullopt;
    return TestFunction::classify(step, located);
  }

 private:
  std::string name_;
  size_t index_;
};

// An extremum of an observable: d(observable)/d(arclength) changes sign.
class ExtremumTest final : public TestFunction {
 public:
  ExtremumTest(std::string name, size_t index) : name_(std::move(name)), index_(index) {}
  SpecialPointType type() const override { return SpecialPointType::extremum; }
  std::string observable() const override { return name_; }
  TestNeeds needs() const override { return {.slopes = true}; }
  double value(const PointState& p) const override { return p.tests.extrema[index_]; }
  bool crossed(const StepContext& step) const override {
    const double a = value(step.before), b = value(step.after);
    if (!sign_change(a, b)) return false;
    const OrbitMeasures &ma = step.before.point.measures, &mb = step.after.point.measures;
    if (!ma.has(name_) || !mb.has(name_)) return true;
    const double fa = ma.get(name_), fb = mb.get(name_);
    const double noise = rounding_level(fa, fb, step.before.point.u, step.after.point.u);
    const bool f_is_noise = std::max(std::abs(fa), std::abs(fb)) <= noise;
    const bool slope_is_noise = kExtremumStep * std::max(std::abs(a), std::abs(b)) <= noise;
    return !(f_is_noise || slope_is_noise);
  }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    if (on_range_end(step, located)) return std::nullopt;
    auto sp = TestFunction::classify(step, located);
    const double v = located.point.measures.get(name_);
    const bool maximum = std::abs(v) >= std::abs(step.before.point.measures.get(name_)) &&
                         std::abs(v) >= std::abs(step.after.point.measures.get(name_));
    sp->note = std::string(maximum ? "maximum" : "minimum") + " of |" + name_ + "|";
    return sp;
  }

 private:
  std::string name_;
  size_t index_;
};

// A user point (AUTO's UZ): a parameter value sampled exactly, solved there rather than
// located by iteration.
class UserPointTest final : public TestFunction {
 public:
  explicit UserPointTest(double at) : at_(at) {}
  SpecialPointType type() const override { return SpecialPointType::user; }
  bool is_detection() const override { return false; }
  TestNeeds needs() const override { return {}; }
  double value(const PointState& p) const override { return p.lambda - at_; }
  bool crossed(const StepContext& step) const override {
    return (at_ - step.before.lambda) * (at_ - step.after.lambda) < 0.0;
  }
  std::optional<LocatedEvent> locate(EventLocator& locator, const StepContext& step) const override {
    std::optional<PointState> at = locator.at_parameter(step.before, step.after, at_);
    if (!at) return std::nullopt;
    const double sigma = arclength(locator.impl(), step.before, *at);
    return LocatedEvent{std::move(*at), sigma};
  }
  std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const override {
    auto sp = TestFunction::classify(step, located);
    sp->stable_before = sp->stable_after = located.point.stable;
    return sp;
  }

 private:
  double at_;
};

}  // namespace

std::vector<std::unique_ptr<TestFunction>> test_functions(const ContinuationSettings& settings, bool half_period) {
  std::vector<std::unique_ptr<TestFunction>> tests;
  tests.push_back(std::make_unique<FoldTest>());
  tests.push_back(std::make_unique<BranchTest>(half_period));
  if (!half_period) tests.push_back(std::make_unique<DoublingTest>());
  tests.push_back(std::make_unique<TorusTest>());
  for (size_t i = 0; i < settings.zero_observables.size(); ++i)
    tests.push_back(std::make_unique<ZeroTest>(settings.zero_observables[i], i));
  for (size_t i = 0; i < settings.extremum_observables.size(); ++i)
    tests.push_back(std::make_unique<ExtremumTest>(settings.extremum_observables[i], i));
  for (double value : settings.user_points) tests.push_back(std::make_unique<UserPointTest>(value));
  return tests;
}

}  // namespace swimcont::detail

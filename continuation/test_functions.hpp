// Event detection and location on a branch (internal to continuation/): one interface,
// TestFunction, that every kind of special point implements (fold, pitchfork or branch point,
// period doubling, torus, zero and extremum of an observable, user point), as AUTO-07p's and
// BifurcationKit's test functions: a value at each point whose zero is the event, a rule for
// when a step crosses one, a location on the step, and what the located point is
// (docs/theory.md section 7).
//
// A new test function: a class deriving from TestFunction (test_functions.cpp), added to the
// table of test_functions(); what its value reads at a point goes into TestInputs, computed in
// evaluate_test_inputs (once per point, shared with the other tests), behind a TestNeeds flag.
#pragma once

#include "continuation/continuation.hpp"

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swimcont::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative asymmetry below which a full-period orbit is taken to lie on the symmetric set.
constexpr double kSymmetricSet = 1e-2;
// Step in arclength of the central differences behind the extremum test (docs/theory.md section 7).
constexpr double kExtremumStep = 3e-5;

// What the test functions read at one point (docs/theory.md section 7), each quantity computed
// once and shared: the multiplier products serve three tests, the two displaced orbits every
// extremum.
struct TestInputs {
  double fold = kNaN;      // parameter component of the tangent
  double branch = kNaN;    // symmetric branch: det(I + DP) (pitchfork); full: det(I - M) (branch point)
  double doubling = kNaN;  // full branch: det(I + M)
  int unstable_pairs = 0;  // complex pairs (of DP, or of M) outside the unit circle
  double pair_distance = kNaN;  // |mu| - 1 of the complex pair nearest the unit circle
  double pair_angle = kNaN;     // its argument
  std::vector<double> zeros;    // the zero observables' values, in ContinuationSettings order
  std::vector<double> extrema;  // d(observable)/d(arclength) of the extremum observables
};

// What has to be computed at a point for some test inputs: the trial points of a location
// compute only what the located test reads.
struct TestNeeds {
  bool multipliers = false;  // the bifurcation tests (branch, doubling, torus)
  bool measures = false;     // zeros
  bool slopes = false;       // extrema (two displaced orbits)
  static TestNeeds everything() { return {true, true, true}; }
};

// A point on the branch in continuation coordinates, with what is needed to test and store it.
struct PointState {
  BranchPoint point;
  TestInputs tests;
  double lambda = 0.0;
  Eigen::VectorXd symmetry_gap;  // full-period branch of a symmetric model: symmetry_gap samples
};

// The inputs at a point of the corrector's current system (only those `needs` asks for; the
// others NaN).
TestInputs evaluate_test_inputs(const ContinuationRun::Impl& impl, const BranchPoint& point, const TestNeeds& needs);
// A point where the tangent is not defined (an asymmetric branch's end on a known pitchfork):
// the bifurcation and extremum tests blank, and zeros that are round-off there.
void blank_undefined_tests(PointState& point);

bool sign_change(double a, double b);
// Significance of the zero and extremum tests between two points (test_functions.cpp).
double rounding_level(double f_a, double f_b, const Eigen::VectorXd& u_a, const Eigen::VectorXd& u_b);

// One step of a branch, before -> after, on which events are looked for.
struct StepContext {
  const PointState& before;
  const PointState& after;
  const CollocationSystem& system;  // the corrector's current system
  const ContinuationSettings& settings;
  int branch = 0;
  bool half_period() const { return system.symmetry() == OrbitSymmetry::half_period; }
};

// A located event: the point and its arclength from the step's start.
struct LocatedEvent {
  PointState point;
  double sigma = 0.0;
};

class TestFunction;

// The two ways an event is located on a step, through the corrector.
class EventLocator {
 public:
  explicit EventLocator(ContinuationRun::Impl& impl) : impl_(impl) {}
  // A zero of test's value by the Illinois variant of regula falsi on the arclength from the
  // step's start, re-solving the orbit at each trial.
  std::optional<LocatedEvent> zero_of(const TestFunction& test, const StepContext& step);
  // The orbit at a given parameter value between the step's ends (user points, range ends).
  std::optional<PointState> at_parameter(const PointState& a, const PointState& b, double value);
  const ContinuationRun::Impl& impl() const { return impl_; }

 private:
  ContinuationRun::Impl& impl_;
};

class TestFunction {
 public:
  virtual ~TestFunction() = default;
  // What a zero of this test is (before classify refines it).
  virtual SpecialPointType type() const = 0;
  virtual std::string observable() const { return {}; }
  // True for the tests that ContinuationSettings::detect_bifurcations switches (and that are
  // not looked for on the first step off a branch point); user points are always sampled.
  virtual bool is_detection() const { return true; }
  // What a trial point of the location must compute for value().
  virtual TestNeeds needs() const = 0;
  virtual double value(const PointState& point) const = 0;
  // Whether the step crosses a zero worth locating: by default a sign change of value().
  virtual bool crossed(const StepContext& step) const;
  // The zero on the step: by default regula falsi on the arclength (EventLocator::zero_of).
  virtual std::optional<LocatedEvent> locate(EventLocator& locator, const StepContext& step) const;
  // The special point a located zero is, or nothing when it is none (a zero on a range end, an
  // artefact of the symmetric set). Its label and index are set when it is stored.
  virtual std::optional<SpecialPoint> classify(const StepContext& step, const PointState& located) const;
};

// The tests of a branch of the given formulation, in the order they are located (fold first:
// a branch test that changes sign with the fold's is the fold).
std::vector<std::unique_ptr<TestFunction>> test_functions(const ContinuationSettings& settings, bool half_period);

}  // namespace swimcont::detail

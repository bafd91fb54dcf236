// The orientation state (include/swimcont/model_abi.h, orientation_state): when a model carries
// its body orientation theta among its states, the pose measures start from it, so theta_bar of
// one orbit is the same in `simulate` (core/simulation.cpp) and in continuation's orbit measures
// (core/orbit_observables.cpp), and equals the period mean of that state (docs/plugin-guide.md).
#include "core/collocation.hpp"
#include "core/orbit_observables.hpp"
#include "core/simulation.hpp"

#include <swimcont/model_sdk.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace swimcont {
namespace {

// A rigid body turning back and forth: theta' = -theta + a cos(omega t), moving at speed V along
// its axis. The periodic orbit is theta(t) = a (cos(omega t) + omega sin(omega t)) / (1 + omega^2),
// whose period mean is 0 and whose value at t = 0 is a / (1 + omega^2). The body velocity's
// angular rate is theta' itself, so the integrated pose angle is theta up to its starting value.
template <bool kDeclaresOrientation>
struct TurningBody {
  static constexpr const char* name = "turning_body";
  static constexpr const char* description = "theta' = -theta + a cos(omega t), speed V along the axis";
  explicit TurningBody(sdk::Declaration& d)
      : theta(d.state({.name = "theta_1", .angle_period = sdk::kTwoPi})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open})),
        a(d.parameter({.name = "a", .default_value = 0.6})),
        V(d.parameter({.name = "V", .default_value = 1.0})) {
    d.forced(omega);
    d.body_velocity(d.observable({.name = "v_x"}));
    d.observable({.name = "v_y"});
    d.observable({.name = "rate"});
    d.symmetry({-1.0});
    if (kDeclaresOrientation) d.orientation(theta);
  }
  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = -z[theta] + p[a] * cos(p[omega] * t);
  }
  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    using std::cos;
    g[0] = p[V] + 0.0 * z[theta];
    g[1] = 0.0 * z[theta];
    g[2] = -z[theta] + p[a] * cos(p[omega] * t);
  }
  sdk::StateId theta;
  sdk::ParameterId omega, a, V;
};

template <bool kDeclaresOrientation>
std::unique_ptr<Model> turning_body() {
  return std::make_unique<Model>(nullptr, sdk::detail::Table<TurningBody<kDeclaresOrientation>>::table(),
                                 std::vector<int64_t>{});
}

// theta_bar of the last period of a simulation started off the orbit, at theta_1(0) = 0.7.
double simulated_theta_bar(const Model& model) {
  SimulationOptions o;
  o.max_periods = 200;
  o.convergence_tolerance = 1e-11;
  o.integrator.relative_tolerance = 1e-11;
  o.integrator.absolute_tolerance = 1e-13;
  const SimulationResult r = simulate(model, model.default_parameters(), Eigen::VectorXd::Constant(1, 0.7), o);
  EXPECT_TRUE(r.converged);
  return r.periods.back().theta_bar;
}

// theta_bar of the collocation solution (the measure continuation records at every point).
double collocation_theta_bar(const Model& model) {
  const Eigen::VectorXd p = model.default_parameters();
  const double w = p[0], a = p[1];
  CollocationSystem system(model, CollocationMesh(20, 4, 1.0), OrbitSymmetry::none);
  Eigen::VectorXd u = system.discretise([&](double s) {
    const double t = 2.0 * std::numbers::pi * s / w;
    return Eigen::VectorXd::Constant(1, a * (std::cos(w * t) + w * std::sin(w * t)) / (1.0 + w * w));
  });
  solve_collocation(system, p, u);
  return measure_orbit(system, u, p).get("theta_bar");
}

TEST(OrientationState, ThetaBarAgreesBetweenSimulateAndContinuationAndIsTheStateMean) {
  const auto model = turning_body<true>();
  ASSERT_EQ(model->orientation_state(), 0);
  const double simulated = simulated_theta_bar(*model), collocated = collocation_theta_bar(*model);
  // The true period mean of theta_1 is 0; the integrator tolerance and the collocation order
  // (NTST 20, NCOL 4) each leave far less than 1e-7.
  EXPECT_NEAR(simulated, 0.0, 1e-7);
  EXPECT_NEAR(collocated, 0.0, 1e-7);
  EXPECT_NEAR(simulated, collocated, 1e-7);
}

TEST(OrientationState, WithoutTheDeclarationThePoseStartsAtZeroAndTheMeasuresDisagree) {
  // The same model without the declaration: simulate's pose starts at 0 where theta_1 = 0.7, the
  // orbit measure's at 0 where theta_1 = a / (1 + omega^2) = 0.3; theta_bar is then off by those.
  const auto model = turning_body<false>();
  ASSERT_EQ(model->orientation_state(), -1);
  EXPECT_NEAR(simulated_theta_bar(*model), -0.7, 1e-7);
  EXPECT_NEAR(collocation_theta_bar(*model), -0.3, 1e-7);
}

}  // namespace
}  // namespace swimcont

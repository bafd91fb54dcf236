// The magnetic swimmer plugin `magnetic` (docs/model.md, "The magnetic swimmer"): N links with
// passive springs and a magnetised head in an oscillating field, written against the SDK with a
// scalar-templated right-hand side (the SDK derives the Jacobians). The head's absolute angle
// theta_1 is a state: declared as the orientation state (the pose angle is theta_1) and as an
// angle state (theta_1 and theta_1 + 2 pi are one configuration).
#include "magnetic_swimmer.hpp"

#include <swimcont/model_sdk.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

namespace sdk = swimcont::sdk;
namespace magnetic = swimcont::magnetic;

struct MagneticSwimmer {
  static constexpr const char* name = "magnetic";
  static constexpr const char* description =
      "N-link swimmer in Stokes flow with passive joint springs k_i and a magnetised head in a field swinging as "
      "b sin(omega t): head torque m_B0 sin(b sin(omega t) - theta_1)";

  static std::vector<sdk::Option> options() { return {{"links", 3, "number of links N (joints N-1)", 2, 16}}; }
  // The state dimension N with compile-time (fixed-size) derivatives: the default three links
  // (docs/plugin-guide.md, "Fast derivatives"); other N take the run-time sized ones.
  static constexpr std::array<int, 1> fixed_state_dimensions{3};

  explicit MagneticSwimmer(sdk::Declaration& d) : links(static_cast<int>(d.option("links"))) {
    theta_1 = d.state({.name = "theta_1", .angle_period = sdk::kTwoPi});
    std::vector<sdk::StateId> phi;
    for (int i = 1; i < links; ++i) phi.push_back(d.state({.name = "phi_" + std::to_string(i)}));
    omega = d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                         .doc = "field frequency (period 2 pi / omega)"});
    m_B0 = d.parameter({.name = "m_B0", .default_value = 1.0, .lower = 0.0,
                        .doc = "magnetic moment times field strength: the largest head torque"});
    b = d.parameter({.name = "b", .default_value = 1.0, .unit = "rad", .doc = "amplitude of the field's swing"});
    for (int i = 1; i < links; ++i)
      k.push_back(d.parameter({.name = "k_" + std::to_string(i), .default_value = 1.0, .lower = 0.0,
                               .doc = "torsion spring stiffness at joint " + std::to_string(i)}));
    const sdk::ObservableId velocity =
        d.observable({.name = "body_velocity_x", .doc = "v_x: velocity of the head's centre along its axis (head frame)"});
    d.observable({.name = "body_velocity_y", .doc = "v_y: velocity of the head's centre normal to its axis (head frame)"});
    d.observable({.name = "body_angular_velocity", .doc = "theta_1': angular velocity of the head"});
    d.observable({.name = "input_power", .doc = "M theta_1': power of the magnetic torque (its period mean is the dissipation)"});
    d.forced(omega);
    d.orientation(theta_1);
    d.body_velocity(velocity);
    // f(-z, t + T/2) = -f(z, t): the field direction and every state change sign (docs/model.md).
    d.symmetry(std::vector<double>(links, -1.0));
    // Links of length 1 from the head, the head the reference link: link i at theta_1 + phi_1 + ..
    // + phi_{i-1} (theta the pose angle, which is theta_1).
    std::vector<sdk::BodyLink> body(links);
    for (int i = 1; i < links; ++i)
      for (int j = 0; j < i; ++j) body[i].terms.push_back({phi[j], 1.0});
    d.body(std::move(body), 0);
  }

  template <class S>
  S torque(const S& t, const S* z, const S* p) const {
    using std::sin;
    return p[m_B0] * sin(p[b] * sin(p[omega] * t) - z[theta_1]);
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    std::vector<S> xi(links + 2), stiffness(links - 1);
    for (int j = 0; j + 1 < links; ++j) stiffness[j] = p[k[j]];
    magnetic::generalized_velocity(links, z, torque(t, z, p), stiffness.data(), xi.data());
    for (int i = 0; i < links; ++i) f[i] = xi[2 + i];
  }

  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    std::vector<S> xi(links + 2), stiffness(links - 1);
    for (int j = 0; j + 1 < links; ++j) stiffness[j] = p[k[j]];
    const S M = torque(t, z, p);
    magnetic::generalized_velocity(links, z, M, stiffness.data(), xi.data());
    g[0] = xi[0];
    g[1] = xi[1];
    g[2] = xi[2];
    g[3] = M * xi[2];
  }

  int links;
  sdk::StateId theta_1;
  sdk::ParameterId omega, m_B0, b;
  std::vector<sdk::ParameterId> k;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(MagneticSwimmer)

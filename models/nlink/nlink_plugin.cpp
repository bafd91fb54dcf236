// The N-link swimmer plugin `nlink`: the SDK face of models/nlink/nlink_swimmer.hpp.
// Structural options: links (N), body_link (reference link of the body frame).
// State phi_1..phi_{N-1}; parameters omega, drag_ratio, psi, A_i, k_i, gamma_i;
// observables: body velocity (v_x, v_y, thetadot) of the reference link and input power.
// Jacobians are analytic (the SDK's automatic differentiation is not used), and the one
// evaluation shares one velocity solve between its outputs. See docs/model.md.
#include "nlink_dense.hpp"
#include "nlink_swimmer.hpp"

#include <swimcont/model_sdk.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace {

namespace sdk = swimcont::sdk;
namespace nlink = swimcont::nlink;

// The paper's sizes (N = 2, 3 and the six-link swimmer of cases 7-9) take the dense formulation
// with fixed sizes (its small-chain kernels: less than half the instructions of the recursive
// sweeps at N = 2, 3 and 0.72 times them at N = 6, docs/benchmarks.md "The N-link model's
// evaluation for small chains"); every other N the recursive one (docs/model.md, "Long chains");
// tests/nlink_long_chain_test.cpp holds the two to each other.
using SwimmerVariant = std::variant<nlink::DenseNLinkSwimmer<2>, nlink::DenseNLinkSwimmer<3>, nlink::DenseNLinkSwimmer<6>,
                                    nlink::NLinkSwimmer<Eigen::Dynamic>>;

SwimmerVariant make_swimmer(int links, int body_link) {
  switch (links) {
    case 2: return SwimmerVariant(std::in_place_index<0>, links, body_link);
    case 3: return SwimmerVariant(std::in_place_index<1>, links, body_link);
    case 6: return SwimmerVariant(std::in_place_index<2>, links, body_link);
    default: return SwimmerVariant(std::in_place_index<3>, links, body_link);
  }
}

constexpr int kMaxLinks = 128;

struct NLinkModel {
  static constexpr const char* name = "nlink";
  static constexpr const char* description =
      "N-link swimmer in Stokes flow, joints driven by torque A_i sin(omega t + gamma_i - (i-1) psi) and "
      "torsion springs k_i";

  static std::vector<sdk::Option> options() {
    // N <= kMaxLinks: the swimmer itself has no bound (tests/nlink_long_chain_test.cpp checks it
    // to 128 links); the bound keeps a mistyped N from asking for gigabytes (collocation at
    // NTST 50 and N = 128 holds about 0.36 GB of Jacobian and factors).
    return {{"links", 3, "number of links N (joints N-1)", 2, kMaxLinks},
            {"body_link", 0, "reference link of the body frame, 1 = head; 0 = middle link for odd N, head for even N",
             0, kMaxLinks},
            {"free_joint", 0,
             "a joint with no spring, 0 = none: its k_i is fixed at 0 and its angle phi_i is an angle state "
             "(docs/model.md, angle states)",
             0, kMaxLinks - 1}};
  }

  // The parameters are declared by name in the order of nlink::ParameterLayout, the index
  // list the swimmer's analytic code reads (nlink_chain.hpp); each declared index is checked
  // against it here, so the two cannot drift apart unnoticed.
  explicit NLinkModel(sdk::Declaration& d)
      : links(static_cast<int>(d.option("links"))),
        swimmer(make_swimmer(links, static_cast<int>(d.option("body_link")))) {
    const int joints = links - 1;
    const nlink::ParameterLayout layout{joints};
    // Only a joint without spring has a 2 pi-periodic right-hand side in its angle (H(phi) is,
    // the torque -k_i phi_i is not): that angle alone is declared an angle state (docs/model.md).
    const int free_joint = static_cast<int>(d.option("free_joint"));
    if (free_joint > joints)
      throw std::invalid_argument("nlink: free_joint = " + std::to_string(free_joint) + ", but there are only " +
                                  std::to_string(joints) + " joints");
    std::vector<sdk::StateId> phi;
    for (int i = 1; i <= joints; ++i)
      phi.push_back(d.state({.name = "phi_" + std::to_string(i), .angle_period = i == free_joint ? sdk::kTwoPi : 0.0}));
    auto declare = [&](int expected, sdk::Parameter parameter) {
      const std::string name = parameter.name;
      const sdk::ParameterId id = d.parameter(std::move(parameter));
      if (id.value != expected)
        throw std::logic_error("nlink: parameter '" + name + "' declared at index " + std::to_string(id.value) +
                               ", but the swimmer reads it at " + std::to_string(expected));
      return id;
    };
    const sdk::ParameterId omega =
        declare(layout.omega, {.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                               .doc = "forcing frequency (period 2 pi / omega)"});
    declare(layout.drag_ratio, {.name = "drag_ratio", .default_value = 2.0, .lower = 0.0,
                                .bounds = sdk::Bounds::lower_open, .doc = "normal to tangential drag coefficient c_n / c_t"});
    declare(layout.psi, {.name = "psi", .default_value = 0.0, .unit = "rad",
                         .doc = "phase lag between consecutive joints: joint i is forced at -(i-1) psi"});
    for (int i = 1; i <= joints; ++i)
      declare(layout.amplitude(i - 1),
              {.name = "A_" + std::to_string(i), .default_value = 0.0, .doc = "torque amplitude at joint " + std::to_string(i)});
    for (int i = 1; i <= joints; ++i)
      declare(layout.stiffness(i - 1),
              i == free_joint ? sdk::Parameter{.name = "k_" + std::to_string(i), .default_value = 0.0, .lower = 0.0,
                                               .upper = 0.0, .doc = "no spring at joint " + std::to_string(i) +
                                                                        " (option free_joint): fixed at 0"}
                              : sdk::Parameter{.name = "k_" + std::to_string(i), .default_value = 1.0, .lower = 0.0,
                                               .doc = "torsion spring stiffness at joint " + std::to_string(i)});
    for (int i = 1; i <= joints; ++i)
      declare(layout.phase(i - 1), {.name = "gamma_" + std::to_string(i), .default_value = 0.0, .unit = "rad",
                                    .doc = "torque phase at joint " + std::to_string(i)});
    const sdk::ObservableId velocity = d.observable(
        {.name = "body_velocity_x", .doc = "v_x: velocity of the reference link centre along its axis (body frame)"});
    d.observable({.name = "body_velocity_y", .doc = "v_y: velocity of the reference link centre normal to its axis (body frame)"});
    d.observable({.name = "body_angular_velocity", .doc = "thetadot: angular velocity of the reference link"});
    d.observable({.name = "input_power", .doc = "tau . phidot, equal to the viscous dissipation"});
    d.forced(omega);
    d.body_velocity(velocity);
    d.symmetry(std::vector<double>(joints, -1.0));  // f(-z, t + T/2) = -f(z, t), docs/theory.md section 5
    // The body for figures (docs/model.md): links of length 1 from the head, link i at angle
    // theta + beta_i, beta_i the sum of the joint angles between the reference link r and link i
    // (phi_j = theta_{j+1} - theta_j): +phi_j for r <= j < i, -phi_j for i <= j < r.
    const int r = std::visit([](const auto& s) { return s.reference_link(); }, swimmer) - 1;
    std::vector<sdk::BodyLink> body(links);
    for (int i = 0; i < links; ++i) {
      for (int j = r; j < i; ++j) body[i].terms.push_back({phi[j], 1.0});
      for (int j = i; j < r; ++j) body[i].terms.push_back({phi[j], -1.0});
    }
    d.body(std::move(body), r);
  }

  // Everything asked for in one call, sharing one velocity solve (collocation calls this at
  // every point): the swimmer's evaluate gives f, df/dz, df/dt and either the whole df/dp or
  // one of its columns.
  void evaluate(const swimcont_evaluation& e) const {
    std::visit([&](const auto& s) { evaluate_with(s, e); }, swimmer);
  }

  template <class Swimmer>
  void evaluate_with(const Swimmer& s, const swimcont_evaluation& e) const {
    const int n = links - 1;
    const auto count = static_cast<int>(e.parameter_column_count);
    const double* z = e.z;
    const double* p = e.p;
    bool whole = e.dfdp && count == nlink::ParameterLayout{n}.count();
    for (int j = 0; whole && j < count; ++j) whole = e.parameter_columns[j] == j;
    if (!e.f && !e.dfdz && !e.dfdp && !e.dfdt) {
      // observables alone: one velocity solve, in s.observables below
    } else if (!e.dfdp || count == 0) {
      s.evaluate(e.t, z, p, e.f, e.dfdz, -1, nullptr, e.dfdt);
    } else if (whole) {
      s.evaluate(e.t, z, p, e.f, e.dfdz, -1, e.dfdp, e.dfdt);
    } else {
      for (int j = 0; j < count; ++j) {
        const int64_t k = e.parameter_columns[j];
        if (k < 0 || k >= nlink::ParameterLayout{n}.count())
          throw std::out_of_range("parameter column index " + std::to_string(k) + " out of range");
        s.evaluate(e.t, z, p, j == 0 ? e.f : nullptr, j == 0 ? e.dfdz : nullptr, static_cast<int>(k), e.dfdp + j * n,
                   j == 0 ? e.dfdt : nullptr);
      }
    }
    if (e.g) s.observables(e.t, z, p, e.g);
    if (e.dgdz) throw std::logic_error("nlink gives no observables Jacobian dg/dz");
  }

  int links;
  SwimmerVariant swimmer;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(NLinkModel)

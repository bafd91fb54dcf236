// The N-link swimmer plugin `nlink`: the SDK face of models/nlink/nlink_swimmer.hpp.
// Structural options: links (N), body_link (reference link of the body frame).
// State phi_1..phi_{N-1}; parameters omega, drag_ratio, psi, A_i, k_i, gamma_i;
// observables: body velocity (v_x, v_y, thetadot) of the reference link and input power.
// Jacobians are analytic (the SDK's automatic differentiation is not used), and the combined
// evaluations (evaluate, evaluate_parameter) share one velocity solve. See docs/model.md.
#include "nlink_swimmer.hpp"

#include <swimcont/model_sdk.hpp>

#include <memory>
#include <string>
#include <variant>

namespace {

using swimcont::sdk::kInfinity;
namespace nlink = swimcont::nlink;

// Small paper sizes get fixed-size Eigen types (faster); every other N the dynamic one.
using SwimmerVariant = std::variant<nlink::NLinkSwimmer<2>, nlink::NLinkSwimmer<3>, nlink::NLinkSwimmer<6>,
                                    nlink::NLinkSwimmer<Eigen::Dynamic>>;

SwimmerVariant make_swimmer(int links, int body_link) {
  switch (links) {
    case 2: return SwimmerVariant(std::in_place_index<0>, links, body_link);
    case 3: return SwimmerVariant(std::in_place_index<1>, links, body_link);
    case 6: return SwimmerVariant(std::in_place_index<2>, links, body_link);
    default: return SwimmerVariant(std::in_place_index<3>, links, body_link);
  }
}

struct NLinkModel {
  static constexpr const char* name = "nlink";
  static constexpr const char* description =
      "N-link swimmer in Stokes flow, joints driven by torque A_i sin(omega t + gamma_i - (i-1) psi) and "
      "torsion springs k_i";

  static std::vector<swimcont::sdk::Option> options() {
    return {{"links", 3, "number of links N (joints N-1)", 2, 64},
            {"body_link", 0, "reference link of the body frame, 1 = head; 0 = middle link for odd N, head for even N",
             0, 64}};
  }

  explicit NLinkModel(const std::vector<int64_t>& options)
      : links(static_cast<int>(options.at(0))), swimmer(make_swimmer(links, static_cast<int>(options.at(1)))) {}

  swimcont::sdk::ModelDescription describe() const {
    swimcont::sdk::ModelDescription d;
    const int joints = links - 1;
    for (int i = 1; i <= joints; ++i) d.state_names.push_back("phi_" + std::to_string(i));
    d.parameters = {{"omega", 1.0, "forcing frequency (period 2 pi / omega)", 0.0, kInfinity, true, false},
                    {"drag_ratio", 2.0, "normal to tangential drag coefficient c_n / c_t", 0.0, kInfinity, true, false},
                    {"psi", 0.0, "phase lag between consecutive joints: joint i is forced at -(i-1) psi"}};
    for (int i = 1; i <= joints; ++i)
      d.parameters.push_back({"A_" + std::to_string(i), 0.0, "torque amplitude at joint " + std::to_string(i)});
    for (int i = 1; i <= joints; ++i)
      d.parameters.push_back({"k_" + std::to_string(i), 1.0, "torsion spring stiffness at joint " + std::to_string(i),
                              0.0, kInfinity, false, false});
    for (int i = 1; i <= joints; ++i)
      d.parameters.push_back({"gamma_" + std::to_string(i), 0.0, "torque phase at joint " + std::to_string(i)});
    d.observables = {{"body_velocity_x", "v_x: velocity of the reference link centre along its axis (body frame)"},
                     {"body_velocity_y", "v_y: velocity of the reference link centre normal to its axis (body frame)"},
                     {"body_angular_velocity", "thetadot: angular velocity of the reference link"},
                     {"input_power", "tau . phidot, equal to the viscous dissipation"}};
    d.frequency_parameter = "omega";
    d.body_velocity_observable = "body_velocity_x";
    d.symmetry_sign.assign(joints, -1.0);  // f(-z, t + T/2) = -f(z, t), docs/theory.md section 5
    return d;
  }

  void rhs(double t, const double* z, const double* p, double* f) const {
    std::visit([&](const auto& s) { s.rhs(t, z, p, f); }, swimmer);
  }
  void observables(double t, const double* z, const double* p, double* g) const {
    std::visit([&](const auto& s) { s.observables(t, z, p, g); }, swimmer);
  }
  void jacobian_state(double t, const double* z, const double* p, double* out) const {
    std::visit([&](const auto& s) { s.jacobian_state(t, z, p, out); }, swimmer);
  }
  void jacobian_parameters(double t, const double* z, const double* p, double* out) const {
    std::visit([&](const auto& s) { s.jacobian_parameters(t, z, p, out); }, swimmer);
  }
  void jacobian_time(double t, const double* z, const double* p, double* out) const {
    std::visit([&](const auto& s) { s.jacobian_time(t, z, p, out); }, swimmer);
  }
  // The combined evaluations share one velocity solve (collocation calls them at every point).
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, double* dfdp, double* dfdt) const {
    std::visit([&](const auto& s) { s.evaluate(t, z, p, f, dfdz, -1, dfdp, dfdt); }, swimmer);
  }
  void evaluate_parameter(double t, const double* z, const double* p, int64_t parameter, double* f, double* dfdz,
                          double* dfdp_column, double* dfdt) const {
    std::visit([&](const auto& s) { s.evaluate(t, z, p, f, dfdz, static_cast<int>(parameter), dfdp_column, dfdt); },
               swimmer);
  }

  int links;
  SwimmerVariant swimmer;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(NLinkModel)

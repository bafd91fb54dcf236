// A user's model written against the installed SDK only: the forced Duffing oscillator
//   x'' + c x' + k x + b x^3 = A cos(omega t),  state (x, v = x').
// One class with a scalar-templated right-hand side; the SDK derives the Jacobians by
// automatic differentiation and exports the C table (swimcont/model_sdk.hpp).
#include <swimcont/model_sdk.hpp>

#include <cmath>

namespace {

struct ExternalDuffing {
  static constexpr const char* name = "external_duffing";
  static constexpr const char* description = "forced Duffing oscillator x'' + c x' + k x + b x^3 = A cos(omega t)";

  explicit ExternalDuffing(const std::vector<int64_t>&) {}

  swimcont::sdk::ModelDescription describe() const {
    using swimcont::sdk::kInfinity;
    swimcont::sdk::ModelDescription d;
    d.state_names = {"x", "v"};
    d.parameters = {{"omega", 1.0, "forcing frequency", 0.0, kInfinity, true, false},
                    {"c", 0.2, "damping", 0.0, kInfinity},
                    {"k", 1.0, "linear stiffness"},
                    {"b", 0.1, "cubic stiffness"},
                    {"A", 0.5, "forcing amplitude"}};
    d.observables = {{"energy", "x^2/2 + v^2/2"}};
    d.symmetry_sign = {-1.0, -1.0};  // f(-z, t + T/2) = -f(z, t)
    return d;
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = z[1];
    f[1] = p[4] * cos(p[0] * t) - p[1] * z[1] - p[2] * z[0] - p[3] * z[0] * z[0] * z[0];
  }

  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    g[0] = 0.5 * (z[0] * z[0] + z[1] * z[1]);
  }
};

}  // namespace

SWIMCONT_EXPORT_MODEL(ExternalDuffing)

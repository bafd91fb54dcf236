// A user's model written against the installed SDK only: the forced Duffing oscillator
//   x'' + c x' + k x + b x^3 = A cos(omega t),  state (x, v = x').
// One class with a scalar-templated right-hand side; its constructor declares the states and
// parameters by name, the SDK derives the Jacobians by automatic differentiation and exports
// the C table (swimcont/model_sdk.hpp).
#include <swimcont/model_sdk.hpp>

#include <array>
#include <cmath>

namespace {

namespace sdk = swimcont::sdk;

struct ExternalDuffing {
  static constexpr const char* name = "external_duffing";
  static constexpr const char* description = "forced Duffing oscillator x'' + c x' + k x + b x^3 = A cos(omega t)";
  // Fixed-size derivatives for its two states (docs/plugin-guide.md, "Fast derivatives").
  static constexpr std::array<int, 1> fixed_state_dimensions{2};

  explicit ExternalDuffing(sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                           .doc = "forcing frequency"})),
        c(d.parameter({.name = "c", .default_value = 0.2, .lower = 0.0, .doc = "damping"})),
        k(d.parameter({.name = "k", .default_value = 1.0, .doc = "linear stiffness"})),
        b(d.parameter({.name = "b", .default_value = 0.1, .doc = "cubic stiffness"})),
        A(d.parameter({.name = "A", .default_value = 0.5, .doc = "forcing amplitude"})) {
    d.observable({.name = "energy", .doc = "x^2/2 + v^2/2"});
    d.forced(omega);
    d.symmetry({-1.0, -1.0});  // f(-z, t + T/2) = -f(z, t)
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[x] = z[v];
    f[v] = p[A] * cos(p[omega] * t) - p[c] * z[v] - p[k] * z[x] - p[b] * z[x] * z[x] * z[x];
  }

  template <class S>
  void observables(const S&, const S* z, const S*, S* g) const {
    g[0] = 0.5 * (z[x] * z[x] + z[v] * z[v]);
  }

  sdk::StateId x, v;
  sdk::ParameterId omega, c, k, b, A;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(ExternalDuffing)

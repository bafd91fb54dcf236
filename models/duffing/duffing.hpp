// The forced Duffing oscillator  x'' + c x' + k x + b x^3 = A cos(omega t),  state (x, v).
// A test model with an odd nonlinearity: f(-z, t + T/2) = -f(z, t), the same Z2 symmetry
// as the swimmers. Jacobians come from the SDK's automatic differentiation. The class is shared by
// the duffing plugin (duffing.cpp) and a test plugin derived from it (models/gated_duffing).
#pragma once

#include <swimcont/model_sdk.hpp>

#include <cmath>

namespace swimcont_models {

namespace sdk = swimcont::sdk;

struct Duffing {
  static constexpr const char* name = "duffing";
  static constexpr const char* description = "forced Duffing oscillator x'' + c x' + k x + b x^3 = A cos(omega t)";

  explicit Duffing(sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                           .doc = "forcing frequency"})),
        c(d.parameter({.name = "c", .default_value = 0.2, .doc = "damping"})),
        k(d.parameter({.name = "k", .default_value = 1.0, .doc = "linear stiffness"})),
        b(d.parameter({.name = "b", .default_value = 0.1, .doc = "cubic stiffness"})),
        A(d.parameter({.name = "A", .default_value = 0.5, .doc = "forcing amplitude"})) {
    d.observable({.name = "energy", .doc = "x^2/2 + v^2/2"});
    d.forced(omega);
    d.symmetry({-1.0, -1.0});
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

}  // namespace swimcont_models

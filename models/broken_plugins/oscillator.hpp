// The forced linear oscillator x'' + c x' + k x = A cos(omega t) that the broken test plugins
// share; each plugin breaks it in its own way.
#pragma once

#include <swimcont/model_sdk.hpp>

#include <cmath>
#include <limits>

namespace broken {

using swimcont::sdk::kInfinity;

struct Oscillator {
  static constexpr const char* description = "linear oscillator (a broken plugin, for tests)";

  explicit Oscillator(swimcont::sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0,
                           .bounds = swimcont::sdk::Bounds::lower_open, .doc = "forcing frequency"})),
        c(d.parameter({.name = "c", .default_value = 0.3, .doc = "damping"})),
        k(d.parameter({.name = "k", .default_value = 2.0, .doc = "stiffness"})),
        A(d.parameter({.name = "A", .default_value = 1.0, .doc = "forcing amplitude"})),
        nan_above(d.parameter({.name = "nan_above", .default_value = kInfinity,
                               .doc = "the right-hand side is NaN for omega above this"})) {
    d.forced(omega);
    d.symmetry({-1.0, -1.0});
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[x] = z[v];
    f[v] = p[A] * cos(p[omega] * t) - p[c] * z[v] - p[k] * z[x];
    if (p[omega] > p[nan_above]) f[v] = f[v] * std::numeric_limits<double>::quiet_NaN();
  }

  swimcont::sdk::StateId x, v;
  swimcont::sdk::ParameterId omega, c, k, A, nan_above;
};

}  // namespace broken

// Forced damped linear oscillator  x'' + c x' + k x = A cos(omega t),  state (x, v).
// Its periodic solution is known exactly, x(t) = Re(A e^{i omega t} / (k - omega^2 + i c omega)),
// and its Floquet multipliers are exp(lambda T) for the roots lambda of lambda^2 + c lambda + k:
// the reference for the collocation order and Floquet tests.
#include <swimcont/model_sdk.hpp>

#include <cmath>

namespace {

namespace sdk = swimcont::sdk;

struct LinearOscillator {
  static constexpr const char* name = "linear_oscillator";
  static constexpr const char* description = "forced damped linear oscillator x'' + c x' + k x = A cos(omega t)";

  explicit LinearOscillator(sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                           .doc = "forcing frequency"})),
        c(d.parameter({.name = "c", .default_value = 0.3, .doc = "damping"})),
        k(d.parameter({.name = "k", .default_value = 2.0, .doc = "stiffness"})),
        A(d.parameter({.name = "A", .default_value = 1.0, .doc = "forcing amplitude"})) {
    d.observable({.name = "x", .doc = "displacement"});
    d.forced(omega);
    d.symmetry({-1.0, -1.0});
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[x] = z[v];
    f[v] = p[A] * cos(p[omega] * t) - p[c] * z[v] - p[k] * z[x];
  }

  template <class S>
  void observables(const S&, const S* z, const S*, S* g) const {
    g[0] = z[x];
  }

  sdk::StateId x, v;
  sdk::ParameterId omega, c, k, A;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(LinearOscillator)

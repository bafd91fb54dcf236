// An autonomous model, the Van der Pol oscillator x'' - mu (1 - x^2) x' + x = 0: valid (the loader
// accepts it and Model reports ModelKind::autonomous, `swimcont check-plugin` passes on it), but
// the commands follow forced orbits only for now and refuse it with a message
// (tests/plugin_loader_test.cpp).
#include <swimcont/model_sdk.hpp>

namespace {

namespace sdk = swimcont::sdk;

struct AutonomousOscillator {
  static constexpr const char* name = "autonomous_oscillator";
  static constexpr const char* description = "Van der Pol oscillator x'' - mu (1 - x^2) x' + x = 0 (autonomous)";

  explicit AutonomousOscillator(sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        mu(d.parameter({.name = "mu", .default_value = 1.0, .lower = 0.0, .doc = "nonlinear damping"})) {
    d.autonomous();
    d.symmetry({-1.0, -1.0});  // f(-z) = -f(z)
  }

  template <class S>
  void rhs(const S&, const S* z, const S* p, S* f) const {
    f[x] = z[v];
    f[v] = p[mu] * (1.0 - z[x] * z[x]) * z[v] - z[x];
  }

  sdk::StateId x, v;
  sdk::ParameterId mu;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(AutonomousOscillator)

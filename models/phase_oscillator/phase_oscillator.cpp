// A forced phase oscillator with a driven linear filter, the reference for rotating orbits
// (docs/theory.md section 12):
//   theta' = nu + eps sin(omega t - theta),   y' = -y + cos(theta),
// theta an angle state (period 2 pi). Phase-locked 1:1 it rotates, theta(t) = omega t + phi with
// sin(phi) = (nu - omega) / eps (|nu - omega| < eps), so theta(T) = theta(0) + 2 pi (winding 1);
// y(t) = Re(e^{i (omega t + phi)} / (1 + i omega)). Its Floquet multipliers are
// exp(-eps cos(phi) T) (theta) and exp(-T) (y): the locked orbit with cos(phi) > 0 is stable.
#include <swimcont/model_sdk.hpp>

#include <cmath>

namespace {

namespace sdk = swimcont::sdk;

struct PhaseOscillator {
  static constexpr const char* name = "phase_oscillator";
  static constexpr const char* description =
      "forced phase oscillator theta' = nu + eps sin(omega t - theta) with a filter y' = -y + cos(theta)";

  explicit PhaseOscillator(sdk::Declaration& d)
      : theta(d.state({.name = "theta", .angle_period = sdk::kTwoPi})),
        y(d.state({.name = "y"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                           .doc = "forcing frequency"})),
        nu(d.parameter({.name = "nu", .default_value = 1.2, .doc = "natural frequency of the phase"})),
        eps(d.parameter({.name = "eps", .default_value = 0.5, .doc = "coupling to the forcing"})) {
    d.observable({.name = "rate", .doc = "theta'"});
    d.forced(omega);
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    using std::sin;
    f[theta] = p[nu] + p[eps] * sin(p[omega] * t - z[theta]);
    f[y] = -z[y] + cos(z[theta]);
  }

  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    using std::sin;
    g[0] = p[nu] + p[eps] * sin(p[omega] * t - z[theta]);
  }

  sdk::StateId theta, y;
  sdk::ParameterId omega, nu, eps;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(PhaseOscillator)

// Forced damped linear oscillator  x'' + c x' + k x = A cos(omega t),  state (x, v).
// Its periodic solution is known exactly, x(t) = Re(A e^{i omega t} / (k - omega^2 + i c omega)),
// and its Floquet multipliers are exp(lambda T) for the roots lambda of lambda^2 + c lambda + k:
// the reference for the collocation order and Floquet tests.
#include <swimcont/model_sdk.hpp>

#include <cmath>

namespace {

using swimcont::sdk::kInfinity;

struct LinearOscillator {
  static constexpr const char* name = "linear_oscillator";
  static constexpr const char* description = "forced damped linear oscillator x'' + c x' + k x = A cos(omega t)";

  explicit LinearOscillator(const std::vector<int64_t>&) {}

  swimcont::sdk::ModelDescription describe() const {
    swimcont::sdk::ModelDescription d;
    d.state_names = {"x", "v"};
    d.parameters = {{"omega", 1.0, "forcing frequency", 0.0, kInfinity, true, false},
                    {"c", 0.3, "damping"},
                    {"k", 2.0, "stiffness"},
                    {"A", 1.0, "forcing amplitude"}};
    d.observables = {{"x", "displacement"}};
    d.symmetry_sign = {-1.0, -1.0};
    return d;
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = z[1];
    f[1] = p[3] * cos(p[0] * t) - p[1] * z[1] - p[2] * z[0];
  }

  template <class S>
  void observables(const S& t, const S* z, const S* p, S* g) const {
    g[0] = z[0];
  }
};

}  // namespace

SWIMCONT_EXPORT_MODEL(LinearOscillator)

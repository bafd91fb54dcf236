// A test model that cannot be evaluated beyond a parameter value: the forced linear
// oscillator x'' + c x' + k x = A cos(omega t), whose every evaluation throws ("cannot
// evaluate here") when omega > fail_above. It exercises the error paths: the plugin's message
// reaching the user, Newton failure, step halving and the clean stop with the branch saved.
#include <swimcont/model_sdk.hpp>

#include <cmath>
#include <stdexcept>

namespace {

namespace sdk = swimcont::sdk;

struct FailingOscillator {
  static constexpr const char* name = "failing_oscillator";
  static constexpr const char* description = "linear oscillator that refuses omega > fail_above (for tests)";

  explicit FailingOscillator(sdk::Declaration& d)
      : x(d.state({.name = "x"})),
        v(d.state({.name = "v"})),
        omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0, .bounds = sdk::Bounds::lower_open,
                           .doc = "forcing frequency"})),
        c(d.parameter({.name = "c", .default_value = 0.3, .doc = "damping"})),
        k(d.parameter({.name = "k", .default_value = 2.0, .doc = "stiffness"})),
        A(d.parameter({.name = "A", .default_value = 1.0, .doc = "forcing amplitude"})),
        fail_above(d.parameter({.name = "fail_above", .default_value = sdk::kInfinity,
                                .doc = "evaluations throw for omega above this"})) {
    d.forced(omega);
    d.symmetry({-1.0, -1.0});
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    if (p[omega] > p[fail_above]) throw std::domain_error("omega is beyond fail_above: the model cannot be evaluated here");
    f[x] = z[v];
    f[v] = p[A] * cos(p[omega] * t) - p[c] * z[v] - p[k] * z[x];
  }

  sdk::StateId x, v;
  sdk::ParameterId omega, c, k, A, fail_above;
};

}  // namespace

SWIMCONT_EXPORT_MODEL(FailingOscillator)

// A test model that cannot be evaluated beyond a parameter value: the forced linear
// oscillator x'' + c x' + k x = A cos(omega t), whose every evaluation throws ("cannot
// evaluate here") when omega > fail_above. It exercises the error paths: the plugin's message
// reaching the user, Newton failure, step halving and the clean stop with the branch saved.
#include <swimcont/model_sdk.hpp>

#include <cmath>
#include <stdexcept>

namespace {

using swimcont::sdk::kInfinity;

struct FailingOscillator {
  static constexpr const char* name = "failing_oscillator";
  static constexpr const char* description = "linear oscillator that refuses omega > fail_above (for tests)";

  explicit FailingOscillator(const std::vector<int64_t>&) {}

  swimcont::sdk::ModelDescription describe() const {
    swimcont::sdk::ModelDescription d;
    d.state_names = {"x", "v"};
    d.parameters = {{"omega", 1.0, "forcing frequency", 0.0, kInfinity, true, false},
                    {"c", 0.3, "damping"},
                    {"k", 2.0, "stiffness"},
                    {"A", 1.0, "forcing amplitude"},
                    {"fail_above", kInfinity, "evaluations throw for omega above this"}};
    d.symmetry_sign = {-1.0, -1.0};
    return d;
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    if (p[0] > p[4]) throw std::domain_error("omega is beyond fail_above: the model cannot be evaluated here");
    f[0] = z[1];
    f[1] = p[3] * cos(p[0] * t) - p[1] * z[1] - p[2] * z[0];
  }
};

}  // namespace

SWIMCONT_EXPORT_MODEL(FailingOscillator)

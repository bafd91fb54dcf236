// A model whose analytic df/dz is wrong: the stiffness term has the wrong sign (d f[v] / d x is
// +k instead of -k). Its right-hand side is right, so only a comparison with finite differences
// (`swimcont check-plugin`, tests/check_plugin_test.cpp) can find the mistake.
#include "oscillator.hpp"

namespace {
struct WrongJacobian : broken::Oscillator {
  static constexpr const char* name = "wrong_jacobian";
  using broken::Oscillator::Oscillator;
  // Column-major n x n (include/swimcont/model_sdk.hpp): dfdz[1] is d f[v] / d x.
  void jacobian_state(double, const double*, const double* p, double* dfdz) const {
    dfdz[0] = 0.0;
    dfdz[1] = +p[k];  // wrong: -k
    dfdz[2] = 1.0;
    dfdz[3] = -p[c];
  }
};
}  // namespace

SWIMCONT_EXPORT_MODEL(WrongJacobian)

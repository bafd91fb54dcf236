// A model that declares a symmetry it does not have: S = diag(-1, +1) instead of the forced
// oscillator's S = -I, so f(t + T/2, S z, p) != S f(t, z, p). Everything else is right;
// `swimcont check-plugin` (tests/check_plugin_test.cpp) must report the symmetry alone.
#include "oscillator.hpp"

namespace {
struct WrongSymmetry : broken::Oscillator {
  static constexpr const char* name = "wrong_symmetry";
  explicit WrongSymmetry(swimcont::sdk::Declaration& d) : broken::Oscillator(d) { d.symmetry({-1.0, 1.0}); }
};
}  // namespace

SWIMCONT_EXPORT_MODEL(WrongSymmetry)

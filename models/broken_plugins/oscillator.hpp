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

  explicit Oscillator(const std::vector<int64_t>&) {}

  swimcont::sdk::ModelDescription describe() const {
    swimcont::sdk::ModelDescription d;
    d.state_names = {"x", "v"};
    d.parameters = {{"omega", 1.0, "forcing frequency", 0.0, kInfinity, true, false},
                    {"c", 0.3, "damping"},
                    {"k", 2.0, "stiffness"},
                    {"A", 1.0, "forcing amplitude"},
                    {"nan_above", kInfinity, "the right-hand side is NaN for omega above this"}};
    d.symmetry_sign = {-1.0, -1.0};
    return d;
  }

  template <class S>
  void rhs(const S& t, const S* z, const S* p, S* f) const {
    using std::cos;
    f[0] = z[1];
    f[1] = p[3] * cos(p[0] * t) - p[1] * z[1] - p[2] * z[0];
    if (p[0] > p[4]) f[1] = f[1] * std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace broken

// A model with no state (state_dimension = 0): refused.
#include "defective_info.hpp"

namespace {
struct Model : broken::Oscillator {
  static constexpr const char* name = "zero_states";
  using broken::Oscillator::Oscillator;
};
void patch(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters) {
  (void)info;
  (void)parameters;
  info.state_dimension = 0;
}
}  // namespace

SWIMCONT_EXPORT_DEFECTIVE_MODEL(Model, patch)

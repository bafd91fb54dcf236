// A model whose description has no state names (state_names = NULL): refused, not a crash.
#include "defective_info.hpp"

namespace {
struct Model : broken::Oscillator {
  static constexpr const char* name = "null_state_names";
  using broken::Oscillator::Oscillator;
};
void patch(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters) {
  (void)info;
  (void)parameters;
  info.state_names = nullptr;
}
}  // namespace

SWIMCONT_EXPORT_DEFECTIVE_MODEL(Model, patch)

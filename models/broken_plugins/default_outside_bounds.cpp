// A model whose parameter k has the default 2 outside its range [3, inf): refused.
#include "defective_info.hpp"

namespace {
struct Model : broken::Oscillator {
  static constexpr const char* name = "default_outside_bounds";
  using broken::Oscillator::Oscillator;
};
void patch(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters) {
  (void)info;
  (void)parameters;
  parameters[2].lower = 3.0;
}
}  // namespace

SWIMCONT_EXPORT_DEFECTIVE_MODEL(Model, patch)

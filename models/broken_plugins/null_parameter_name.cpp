// A model whose third parameter (k) has no name (NULL): refused, not a std::string built from NULL.
#include "defective_info.hpp"

namespace {
struct Model : broken::Oscillator {
  static constexpr const char* name = "null_parameter_name";
  using broken::Oscillator::Oscillator;
};
void patch(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters) {
  (void)info;
  (void)parameters;
  parameters[2].name = nullptr;
}
}  // namespace

SWIMCONT_EXPORT_DEFECTIVE_MODEL(Model, patch)

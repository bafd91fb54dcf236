// A model with two parameters named 'c' (the fourth, A, renamed): refused, as configs could not tell them apart.
#include "defective_info.hpp"

namespace {
struct Model : broken::Oscillator {
  static constexpr const char* name = "duplicate_parameter_names";
  using broken::Oscillator::Oscillator;
};
void patch(swimcont_model_info& info, std::vector<swimcont_parameter_info>& parameters) {
  (void)info;
  (void)parameters;
  parameters[3].name = "c";
}
}  // namespace

SWIMCONT_EXPORT_DEFECTIVE_MODEL(Model, patch)

// A plugin built for another model interface version: its version function says so, and the
// loader must refuse it before touching its table.
#include "oscillator.hpp"

namespace {
struct WrongAbi : broken::Oscillator {
  static constexpr const char* name = "wrong_abi";
  using broken::Oscillator::Oscillator;
};
}  // namespace

extern "C" __attribute__((visibility("default"))) uint32_t swimcont_model_abi_version(void) {
  return SWIMCONT_MODEL_ABI_VERSION + 1;
}
extern "C" __attribute__((visibility("default"))) const swimcont_model_table* swimcont_model_get_table(void) {
  return ::swimcont::sdk::detail::Table<WrongAbi>::table();
}

// A library that claims the model interface (its version function is right) but exports no
// model table: the loader must say which symbol is missing.
#include <swimcont/model_abi.h>

extern "C" __attribute__((visibility("default"))) uint32_t swimcont_model_abi_version(void) {
  return SWIMCONT_MODEL_ABI_VERSION;
}

// A plugin built against model interface version 1 (the table of eight evaluation entries):
// its version function says 1. The loader must refuse it naming the version it found and the
// one it needs, before reading its table, whose version-1 layout this swimcont no longer knows.
#include <swimcont/model_abi.h>

namespace {
// The head of a version-1 table: what such a plugin returns (the loader must not read it).
struct VersionOneTableHead {
  uint32_t abi_version = 1;
  uint32_t table_size = sizeof(VersionOneTableHead);
  const char* name = "abi_version_1";
};
const VersionOneTableHead head;
}  // namespace

extern "C" __attribute__((visibility("default"))) uint32_t swimcont_model_abi_version(void) { return 1u; }
extern "C" __attribute__((visibility("default"))) const void* swimcont_model_get_table(void) { return &head; }

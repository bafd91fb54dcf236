#include "apps/version.hpp"

namespace swimcont {
const char* version() { return SWIMCONT_VERSION; }
}  // namespace swimcont

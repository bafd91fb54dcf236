#pragma once

namespace swimcont {
// The swimcont version, "MAJOR.MINOR.PATCH" (the CMake project version).
const char* version();
}  // namespace swimcont

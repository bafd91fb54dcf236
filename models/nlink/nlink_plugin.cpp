// placeholder, replaced by the N-link swimmer
#include <swimcont/model_sdk.hpp>

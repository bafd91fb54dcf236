// The forced Duffing oscillator plugin (the model: duffing.hpp).
#include "duffing.hpp"

using swimcont_models::Duffing;

SWIMCONT_EXPORT_MODEL(Duffing)

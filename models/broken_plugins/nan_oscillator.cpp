// A model that returns NaN instead of failing: for omega > nan_above its right-hand side is not
// a number. swimcont must notice (core/model.cpp checks every result) and say where.
#include "oscillator.hpp"

namespace {
struct NanOscillator : broken::Oscillator {
  static constexpr const char* name = "nan_oscillator";
  using broken::Oscillator::Oscillator;
};
}  // namespace

SWIMCONT_EXPORT_MODEL(NanOscillator)

#include "core/settings_rules.hpp"

#include <cstdio>

namespace swimcont {

namespace {
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

std::string FieldRange::requirement() const {
  if (has_lower() && has_upper()) {
    if (!lower_open && !upper_open) return "must be between " + number(lower) + " and " + number(upper);
    return std::string("must be in ") + (lower_open ? "(" : "[") + number(lower) + ", " + number(upper) +
           (upper_open ? ")" : "]");
  }
  if (has_lower()) {
    if (lower == 0.0) return lower_open ? "must be positive" : "must not be negative";
    return (lower_open ? "must be greater than " : "must be at least ") + number(lower);
  }
  if (has_upper()) return (upper_open ? "must be below " : "must be at most ") + number(upper);
  return "must be a number";
}

std::string range_problem(const FieldRange& range, double value, const char* meaning) {
  std::string out = range.requirement() + ", not " + number(value);
  if (meaning && *meaning) out.append(" (").append(meaning).append(")");
  return out;
}

}  // namespace swimcont

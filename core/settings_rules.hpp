// The admissible values of the numeric fields of a settings struct, stated once, as data.
//
// A settings struct (ContinuationSettings, OrbitSettings, ...) lists its numeric fields' ranges in
// a static field_rules(); its validate() checks them (check_field_rules) beside the invariants
// that join several fields (ds_min <= ds <= ds_max), and the front ends read the same rules: the
// YAML option tables take a key's default and range from its field (OptionSpec::of_field in
// apps/options.hpp), so `--explain`, the key reference of docs/user-guide.md and the messages at
// a key cannot disagree with what the library accepts.
//
//   std::span<const FieldRule<OrbitSettings>> OrbitSettings::field_rules() {
//     static const FieldRule<OrbitSettings> rules[] = {
//         {"ntst", &OrbitSettings::ntst, at_least(2)},
//         {"ncol", &OrbitSettings::ncol, between(2, 7), "Gauss points per interval"}};
//     return rules;
//   }
#pragma once

#include "core/errors.hpp"

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace swimcont {

// An interval of the real line, each end closed or open (or infinite).
struct FieldRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false, upper_open = false;

  bool has_lower() const { return std::isfinite(lower); }
  bool has_upper() const { return std::isfinite(upper); }
  // NaN is in no range.
  bool contains(double v) const {
    return (lower_open ? v > lower : v >= lower) && (upper_open ? v < upper : v <= upper);
  }
  // The same range with an upper end: at_least(1).at_most(100).
  constexpr FieldRange at_most(double v) const { return {lower, v, lower_open, false}; }
  constexpr FieldRange below(double v) const { return {lower, v, lower_open, true}; }
  // "must be at least 2", "must be positive", "must be between 2 and 7", ...
  std::string requirement() const;
};

constexpr FieldRange at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
constexpr FieldRange greater_than(double v) { return {v, std::numeric_limits<double>::infinity(), true, false}; }
constexpr FieldRange between(double a, double b) { return {a, b, false, false}; }

// One numeric field of Settings: its name (as validate() reports it), the member, its range, and
// what a boundary value means when it means something ("0: never").
template <class Settings>
struct FieldRule {
  const char* field;
  std::variant<double Settings::*, int Settings::*, long Settings::*> member;
  FieldRange range;
  const char* meaning = "";

  bool is_integer() const { return member.index() != 0; }
  double value_in(const Settings& s) const {
    return std::visit([&](auto m) { return static_cast<double>(s.*m); }, member);
  }
};

// The problem of a value outside its rule, as SettingsViolation::problem: "must be at least 2, not 1
// (0: never)".
std::string range_problem(const FieldRange& range, double value, const char* meaning);

// Appends a violation for every field of `settings` outside its rule, named prefix + field.
template <class Settings>
void check_field_rules(const Settings& settings, std::vector<SettingsViolation>& out, std::string_view prefix = "") {
  for (const FieldRule<Settings>& rule : Settings::field_rules()) {
    const double v = rule.value_in(settings);
    if (!rule.range.contains(v))
      out.push_back({std::string(prefix) + rule.field, range_problem(rule.range, v, rule.meaning)});
  }
}

// The rule of one field; a field without a rule is a programming error (std::logic_error).
template <class Settings>
const FieldRule<Settings>& rule_of(std::string_view field) {
  for (const FieldRule<Settings>& rule : Settings::field_rules())
    if (field == rule.field) return rule;
  throw std::logic_error("no field rule for '" + std::string(field) + "'");
}

}  // namespace swimcont

// Error types shared by every layer. Each carries a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace swimcont {

// Base of all swimcont errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A plugin could not be found, opened, or is not a valid swimcont model.
class PluginError : public Error {
 public:
  using Error::Error;
};

// A model evaluation failed or returned NaN/Inf; the message names the call, state and parameters.
class ModelEvaluationError : public Error {
 public:
  using Error::Error;
};

// A numerical method failed (Newton divergence, singular matrix, ...).
class NumericalError : public Error {
 public:
  using Error::Error;
};

// A violated invariant of a settings struct (ContinuationSettings::validate and the others): the
// field, in the settings' own names ("ds_min", "parameters.k_1"), and the problem, for a front
// end to report at its own name of the field (a YAML key, a keyword argument).
struct SettingsViolation {
  enum class Kind {
    invalid_value,  // the field has a value it must not have
    unknown_name,   // the field names something that does not exist (an option, a parameter)
  };
  std::string field;
  std::string problem;
  Kind kind = Kind::invalid_value;
};

// Settings with violated invariants, every violation listed; what() gives the first.
class SettingsError : public Error {
 public:
  explicit SettingsError(std::vector<SettingsViolation> violations)
      : Error(violations.empty() ? std::string("invalid settings") : violations.front().field + ": " + violations.front().problem),
        violations_(std::move(violations)) {}
  SettingsError(std::string field, std::string problem)
      : SettingsError(std::vector<SettingsViolation>{{std::move(field), std::move(problem)}}) {}
  const std::vector<SettingsViolation>& violations() const { return violations_; }

 private:
  std::vector<SettingsViolation> violations_;
};

}  // namespace swimcont

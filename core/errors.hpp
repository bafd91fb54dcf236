// Error types shared by every layer. Each carries a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>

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

}  // namespace swimcont

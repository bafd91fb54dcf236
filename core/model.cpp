#include "core/model.hpp"

#include "core/errors.hpp"
#include "core/plugin_loader.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>

namespace swimcont {

bool ParameterInfo::admits(double value) const {
  if (!std::isfinite(value)) return false;
  if (lower_open ? !(value > lower) : !(value >= lower)) return false;
  if (upper_open ? !(value < upper) : !(value <= upper)) return false;
  return true;
}

std::string ParameterInfo::range_text() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << v;
    return s.str();
  };
  // An infinite end is never attained: show it open whatever the flag says.
  const bool open_low = lower_open || std::isinf(lower), open_high = upper_open || std::isinf(upper);
  return std::string(open_low ? "(" : "[") + num(lower) + ", " + num(upper) + (open_high ? ")" : "]");
}

Model::Model(std::shared_ptr<PluginLibrary> library, const swimcont_model_table* table,
             const std::vector<int64_t>& option_values, std::string origin)
    : library_(std::move(library)), table_(table), option_values_(option_values), name_(table->name ? table->name : "?"),
      path_(!origin.empty() ? std::move(origin) : library_ ? library_->path() : "(table in this process)") {
  char error[1024] = {0};
  instance_ = table_->create(option_values.data(), error, sizeof error);
  error[sizeof error - 1] = '\0';
  if (!instance_) throw Error("model '" + name_ + "': cannot create an instance: " + error);
  const swimcont_model_info* info = table_->info(instance_);
  try {
    validate_model_info(info, path_);
  } catch (...) {
    table_->destroy(instance_);  // the destructor does not run for a constructor that throws
    instance_ = nullptr;
    throw;
  }
  n_ = static_cast<int>(info->state_dimension);
  np_ = static_cast<int>(info->parameter_count);
  ng_ = static_cast<int>(info->observable_count);
  for (int i = 0; i < n_; ++i) state_names_.emplace_back(info->state_names[i]);
  for (int i = 0; i < np_; ++i) {
    const auto& p = info->parameters[i];
    parameters_.push_back({p.name, p.doc ? p.doc : "", p.default_value, p.lower, p.upper, p.lower_open != 0,
                           p.upper_open != 0});
  }
  for (int i = 0; i < ng_; ++i)
    observables_.push_back({info->observables[i].name, info->observables[i].doc ? info->observables[i].doc : ""});
  frequency_parameter_ = static_cast<int>(info->frequency_parameter);
  body_velocity_observable_ = static_cast<int>(info->body_velocity_observable);
  if (info->symmetry_sign) symmetry_sign_ = Eigen::Map<const Eigen::VectorXd>(info->symmetry_sign, n_);
  if (table_->table_size >= offsetof(swimcont_model_table, evaluate_parameter) + sizeof(table_->evaluate_parameter))
    evaluate_parameter_ = table_->evaluate_parameter;
}

std::unique_ptr<Model> Model::clone() const {
  return std::make_unique<Model>(library_, table_, option_values_, path_);
}

Model::~Model() {
  if (instance_) table_->destroy(instance_);
}

int Model::parameter_index(std::string_view name) const {
  for (int i = 0; i < np_; ++i)
    if (parameters_[i].name == name) return i;
  std::string known;
  for (const auto& p : parameters_) known += (known.empty() ? "" : ", ") + p.name;
  throw Error("model '" + name_ + "' has no parameter '" + std::string(name) + "' (it has: " + known + ")");
}

int Model::observable_index(std::string_view name) const {
  for (int i = 0; i < ng_; ++i)
    if (observables_[i].name == name) return i;
  throw Error("model '" + name_ + "' has no observable '" + std::string(name) + "'");
}

Eigen::VectorXd Model::default_parameters() const {
  Eigen::VectorXd p(np_);
  for (int i = 0; i < np_; ++i) p[i] = parameters_[i].default_value;
  return p;
}

double Model::period(const Eigen::VectorXd& p) const { return 2.0 * std::numbers::pi / p[frequency_parameter_]; }

// The shortest text that reads back as v (0.3, not 0.29999999999999999).
static std::string shortest(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

void Model::fail(const char* call, double t, const double* z, const double* p, const std::string& why) const {
  std::ostringstream s;
  s << "model '" << name_ << "' (" << path_ << "): " << call << " failed at t = " << shortest(t)
    << ", state (";
  for (int i = 0; i < n_; ++i) s << (i ? ", " : "") << state_names_[i] << " = " << shortest(z[i]);
  s << "), parameters (";
  for (int i = 0; i < np_; ++i) s << (i ? ", " : "") << parameters_[i].name << " = " << shortest(p[i]);
  s << "): " << why;
  throw ModelEvaluationError(s.str());
}

void Model::check(int status, const char* call, double t, const double* z, const double* p, const double* out,
                  int count) const {
  if (status != SWIMCONT_OK) {
    const char* msg = table_->last_error ? table_->last_error(instance_) : nullptr;
    fail(call, t, z, p, msg && *msg ? msg : "the model reported an error");
  }
  for (int i = 0; i < count; ++i)
    if (!std::isfinite(out[i])) fail(call, t, z, p, "the result is not finite (entry " + std::to_string(i) + ")");
}

void Model::rhs(double t, const double* z, const double* p, double* f) const {
  check(table_->rhs(instance_, t, z, p, f), "rhs", t, z, p, f, n_);
}
void Model::jacobian_state(double t, const double* z, const double* p, double* dfdz) const {
  check(table_->jacobian_state(instance_, t, z, p, dfdz), "jacobian_state", t, z, p, dfdz, n_ * n_);
}
void Model::jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const {
  check(table_->jacobian_parameters(instance_, t, z, p, dfdp), "jacobian_parameters", t, z, p, dfdp, n_ * np_);
}
void Model::jacobian_time(double t, const double* z, const double* p, double* dfdt) const {
  check(table_->jacobian_time(instance_, t, z, p, dfdt), "jacobian_time", t, z, p, dfdt, n_);
}
void Model::evaluate(double t, const double* z, const double* p, double* f, double* dfdz, double* dfdp,
                     double* dfdt) const {
  if (!table_->evaluate) {
    if (f) rhs(t, z, p, f);
    if (dfdz) jacobian_state(t, z, p, dfdz);
    if (dfdp) jacobian_parameters(t, z, p, dfdp);
    if (dfdt) jacobian_time(t, z, p, dfdt);
    return;
  }
  const int status = table_->evaluate(instance_, t, z, p, f, dfdz, dfdp, dfdt);
  if (f) check(status, "evaluate (rhs)", t, z, p, f, n_);
  if (dfdz) check(status, "evaluate (jacobian_state)", t, z, p, dfdz, n_ * n_);
  if (dfdp) check(status, "evaluate (jacobian_parameters)", t, z, p, dfdp, n_ * np_);
  if (dfdt) check(status, "evaluate (jacobian_time)", t, z, p, dfdt, n_);
  if (!f && !dfdz && !dfdp && !dfdt) check(status, "evaluate", t, z, p, nullptr, 0);
}

void Model::evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter,
                     double* dfdp_column, double* dfdt) const {
  if (dfdp_column && (parameter < 0 || parameter >= np_))
    throw Error("model '" + name_ + "': parameter index " + std::to_string(parameter) + " out of range");
  if (!evaluate_parameter_ || !dfdp_column) {
    double* all = nullptr;
    if (dfdp_column) {
      parameter_jacobian_work_.resize(static_cast<size_t>(n_) * np_);
      all = parameter_jacobian_work_.data();
    }
    evaluate(t, z, p, f, dfdz, all, dfdt);
    if (all) std::copy(all + static_cast<size_t>(n_) * parameter, all + static_cast<size_t>(n_) * (parameter + 1), dfdp_column);
    return;
  }
  const int status = evaluate_parameter_(instance_, t, z, p, parameter, f, dfdz, dfdp_column, dfdt);
  if (f) check(status, "evaluate_parameter (rhs)", t, z, p, f, n_);
  if (dfdz) check(status, "evaluate_parameter (jacobian_state)", t, z, p, dfdz, n_ * n_);
  check(status, "evaluate_parameter (jacobian_parameters)", t, z, p, dfdp_column, n_);
  if (dfdt) check(status, "evaluate_parameter (jacobian_time)", t, z, p, dfdt, n_);
}

void Model::observables(double t, const double* z, const double* p, double* g) const {
  if (ng_ == 0) return;
  check(table_->observables(instance_, t, z, p, g), "observables", t, z, p, g, ng_);
}

Eigen::VectorXd Model::rhs(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
  Eigen::VectorXd f(n_);
  rhs(t, z.data(), p.data(), f.data());
  return f;
}
Eigen::MatrixXd Model::jacobian_state(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
  Eigen::MatrixXd J(n_, n_);
  jacobian_state(t, z.data(), p.data(), J.data());
  return J;
}
Eigen::MatrixXd Model::jacobian_parameters(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
  Eigen::MatrixXd J(n_, np_);
  jacobian_parameters(t, z.data(), p.data(), J.data());
  return J;
}
Eigen::VectorXd Model::observables(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
  Eigen::VectorXd g(ng_);
  observables(t, z.data(), p.data(), g.data());
  return g;
}

}  // namespace swimcont

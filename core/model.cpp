#include "core/model.hpp"

#include "core/errors.hpp"
#include "core/plugin_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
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
    parameters_.push_back({p.name, p.doc ? p.doc : "", p.default_value, p.lower, p.upper,
                           (p.bounds & SWIMCONT_LOWER_OPEN) != 0, (p.bounds & SWIMCONT_UPPER_OPEN) != 0,
                           p.unit ? p.unit : ""});
  }
  for (int i = 0; i < ng_; ++i)
    observables_.push_back({info->observables[i].name, info->observables[i].doc ? info->observables[i].doc : ""});
  kind_ = info->kind == SWIMCONT_MODEL_AUTONOMOUS ? ModelKind::autonomous : ModelKind::forced;
  frequency_parameter_ = static_cast<int>(info->frequency_parameter);
  for (size_t i = 0; i < info->angle_state_count; ++i)
    angle_states_.push_back({static_cast<int>(info->angle_states[i].state), info->angle_states[i].period});
  std::sort(angle_states_.begin(), angle_states_.end(),
            [](const AngleState& a, const AngleState& b) { return a.state < b.state; });
  orientation_state_ = static_cast<int>(info->orientation_state);
  body_velocity_observable_ = static_cast<int>(info->body_velocity_observable);
  if (info->symmetry_sign) symmetry_sign_ = Eigen::Map<const Eigen::VectorXd>(info->symmetry_sign, n_);
  if (info->body) {
    BodyGeometry body;
    body.reference_link = static_cast<int>(info->body->reference_link);
    for (size_t i = 0; i < info->body->link_count; ++i) {
      const swimcont_body_link& l = info->body->links[i];
      BodyLink link{l.length, l.pose_coefficient, {}};
      for (size_t k = 0; k < l.term_count; ++k)
        link.terms.emplace_back(static_cast<int>(l.terms[k].state), l.terms[k].coefficient);
      body.links.push_back(std::move(link));
    }
    body_ = std::move(body);
  }
  has_observables_jacobian_ = (info->flags & SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN) != 0;
  for (int i = 0; i < np_; ++i) all_parameter_columns_.push_back(i);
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

double Model::period(const Eigen::VectorXd& p) const {
  if (kind_ == ModelKind::autonomous)
    throw Error("model '" + name_ + "' is autonomous: it has no forcing period");
  return 2.0 * std::numbers::pi / p[frequency_parameter_];
}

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

namespace {
// x - x is 0 for a finite x and NaN for a NaN or an infinity, and a sum with a NaN term is NaN:
// the sum is 0 exactly when every entry is finite. No branch per entry (the common case, all
// finite, costs a subtraction and an addition per entry: docs/benchmarks.md, "The assembly and
// the condensation for small systems").
double non_finite_sum(const double* x, size_t count) {
  double sum = 0.0;
  for (size_t i = 0; i < count; ++i) sum += x[i] - x[i];
  return sum;
}
bool all_finite(const double* x, size_t count) { return non_finite_sum(x, count) == 0.0; }
}  // namespace

void Model::check(int status, const char* call, const char* output, double t, const double* z, const double* p,
                  const double* out, int count) const {
  auto name = [&] {
    if (!output) return std::string(call);
    return *call ? std::string(call) + " (" + output + ")" : std::string(output);
  };
  if (status != SWIMCONT_OK) {
    const char* msg = table_->last_error ? table_->last_error(instance_) : nullptr;
    fail(name().c_str(), t, z, p, msg && *msg ? msg : "the model reported an error");
  }
  for (int i = 0; i < count; ++i)
    if (!all_finite(out + i, 1)) fail(name().c_str(), t, z, p, "the result is not finite (entry " + std::to_string(i) + ")");
}

void Model::call(const char* what, double t, const double* z, const double* p, const int64_t* columns,
                 size_t column_count, double* f, double* dfdz, double* dfdp, double* dfdt, double* g,
                 double* dgdz) const {
  const swimcont_evaluation e{t, z, p, columns, column_count, f, dfdz, dfdp, dfdt, g, dgdz};
  const int status = table_->evaluate(instance_, &e);
  // The common case, a success with finite outputs, in one scan per output; anything else takes
  // the checks below, which find the first failure and name it (the same message either way).
  const size_t n = static_cast<size_t>(n_), ng = static_cast<size_t>(ng_);
  double sum = 0.0;
  if (f) sum += non_finite_sum(f, n);
  if (dfdz) sum += non_finite_sum(dfdz, n * n);
  if (dfdp) sum += non_finite_sum(dfdp, n * column_count);
  if (dfdt) sum += non_finite_sum(dfdt, n);
  if (g) sum += non_finite_sum(g, ng);
  if (dgdz) sum += non_finite_sum(dgdz, ng * n);
  if (status == SWIMCONT_OK && sum == 0.0) return;
  // A message names the output: "rhs" for f alone (what empty), "evaluate (jacobian_state)" for one of several.
  // A failure is reported by the first output asked for (as version 1 named its separate calls).
  if (!f && !dfdz && !dfdp && !dfdt && !g && !dgdz) check(status, *what ? what : "evaluate", nullptr, t, z, p, nullptr, 0);
  if (f) check(status, what, "rhs", t, z, p, f, n_);
  if (dfdz) check(status, what, "jacobian_state", t, z, p, dfdz, n_ * n_);
  if (dfdp) check(status, what, "jacobian_parameters", t, z, p, dfdp, n_ * static_cast<int>(column_count));
  if (dfdt) check(status, what, "jacobian_time", t, z, p, dfdt, n_);
  if (g) check(status, what, "observables", t, z, p, g, ng_);
  if (dgdz) check(status, what, "observables_jacobian_state", t, z, p, dgdz, ng_ * n_);
}

void Model::rhs(double t, const double* z, const double* p, double* f) const {
  call("", t, z, p, nullptr, 0, f, nullptr, nullptr, nullptr, nullptr, nullptr);
}
void Model::jacobian_state(double t, const double* z, const double* p, double* dfdz) const {
  call("", t, z, p, nullptr, 0, nullptr, dfdz, nullptr, nullptr, nullptr, nullptr);
}
void Model::jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const {
  call("", t, z, p, all_parameter_columns_.data(), all_parameter_columns_.size(), nullptr, nullptr, dfdp, nullptr,
       nullptr, nullptr);
}
void Model::jacobian_time(double t, const double* z, const double* p, double* dfdt) const {
  call("", t, z, p, nullptr, 0, nullptr, nullptr, nullptr, dfdt, nullptr, nullptr);
}
void Model::evaluate(double t, const double* z, const double* p, double* f, double* dfdz, double* dfdp,
                     double* dfdt) const {
  call("evaluate", t, z, p, dfdp ? all_parameter_columns_.data() : nullptr, dfdp ? all_parameter_columns_.size() : 0,
       f, dfdz, dfdp, dfdt, nullptr, nullptr);
}

void Model::evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter,
                     double* dfdp_column, double* dfdt) const {
  if (dfdp_column && (parameter < 0 || parameter >= np_))
    throw Error("model '" + name_ + "': parameter index " + std::to_string(parameter) + " out of range");
  const int64_t column = parameter;
  call("evaluate", t, z, p, dfdp_column ? &column : nullptr, dfdp_column ? 1 : 0, f, dfdz, dfdp_column, dfdt, nullptr,
       nullptr);
}

void Model::observables(double t, const double* z, const double* p, double* g) const {
  if (ng_ == 0) return;
  call("", t, z, p, nullptr, 0, nullptr, nullptr, nullptr, nullptr, g, nullptr);
}

void Model::observables_jacobian_state(double t, const double* z, const double* p, double* dgdz) const {
  if (ng_ == 0) return;
  if (!has_observables_jacobian_)
    throw Error("model '" + name_ + "' does not give the observables' Jacobian dg/dz");
  call("", t, z, p, nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr, dgdz);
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
Eigen::MatrixXd Model::observables_jacobian_state(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const {
  Eigen::MatrixXd J(ng_, n_);
  observables_jacobian_state(t, z.data(), p.data(), J.data());
  return J;
}

}  // namespace swimcont

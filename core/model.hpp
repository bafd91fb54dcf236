// Model: the C++ face of a loaded plugin (core/plugin_loader.hpp). It owns the plugin
// handle and the instance, checks every evaluation for failure and non-finite output, and
// exposes the model's description as plain C++ values. Knows nothing of swimmers.
#pragma once

#include <swimcont/model_abi.h>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swimcont {

struct ParameterInfo {
  std::string name;
  std::string doc;
  double default_value = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  bool lower_open = false;
  bool upper_open = false;
  std::string unit{};  // empty: dimensionless
  // True when value lies in the admissible range.
  bool admits(double value) const;
  // "(0, inf)" style text of the range.
  std::string range_text() const;
};

struct ObservableInfo {
  std::string name;
  std::string doc;
};

struct OptionInfo {
  std::string name;
  std::string doc;
  int64_t default_value = 0;
  int64_t min_value = 0;
  int64_t max_value = 0;
};

// What kind of ODE a model is (swimcont_model_kind, include/swimcont/model_abi.h).
enum class ModelKind { forced, autonomous };

// A state identified modulo `period` (2 pi for an angle).
struct AngleState {
  int state = -1;
  double period = 0.0;
};

// The body as a planar chain of links, head first (swimcont_body_geometry): link i's absolute
// angle is pose_coefficient * theta + sum of coefficient * z[state] over its terms.
struct BodyLink {
  double length = 1.0;
  double pose_coefficient = 1.0;
  std::vector<std::pair<int, double>> terms;  // (state, coefficient)
};
struct BodyGeometry {
  std::vector<BodyLink> links;
  int reference_link = 0;  // its centre is the pose origin
};

class PluginLibrary;  // a dlopen'ed shared library (plugin_loader.hpp)

class Model {
 public:
  // Creates an instance from a table (build_model in plugin_loader.hpp checks the table and the
  // options first); option_values has one entry per table option. What the instance describes
  // is checked by validate_model_info (PluginError naming `origin`, default: the library's path).
  Model(std::shared_ptr<PluginLibrary> library, const swimcont_model_table* table,
        const std::vector<int64_t>& option_values, std::string origin = {});
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  // A fresh instance from the same table and options (no state shared with this one): one per
  // thread for evaluations in parallel (core/thread_pool.hpp), as an instance may cache.
  std::unique_ptr<Model> clone() const;

  const std::string& name() const { return name_; }
  const std::string& library_path() const { return path_; }
  uint32_t abi_version() const { return table_->abi_version; }

  int state_dimension() const { return n_; }
  int parameter_count() const { return np_; }
  int observable_count() const { return ng_; }
  const std::vector<std::string>& state_names() const { return state_names_; }
  const std::vector<ParameterInfo>& parameters() const { return parameters_; }
  const std::vector<ObservableInfo>& observables() const { return observables_; }
  // Index of a parameter or observable by name; throws Error naming the known ones.
  int parameter_index(std::string_view name) const;
  int observable_index(std::string_view name) const;
  Eigen::VectorXd default_parameters() const;

  // Forced (period 2 pi / omega) or autonomous (no forcing: frequency_parameter() is -1 and
  // period() throws Error; the commands refuse such a model for now).
  ModelKind kind() const { return kind_; }
  // omega: the forcing period is 2 pi / p[frequency_parameter()].
  int frequency_parameter() const { return frequency_parameter_; }
  double period(const Eigen::VectorXd& p) const;
  // States identified modulo a period (angles), in state order.
  const std::vector<AngleState>& angle_states() const { return angle_states_; }
  // The state that is the body orientation theta, or -1: the pose angle starts from it.
  int orientation_state() const { return orientation_state_; }
  // The body's links for figures, when the model describes them.
  const std::optional<BodyGeometry>& body() const { return body_; }
  // True when the plugin gives dg/dz (observables_jacobian_state).
  bool has_observables_jacobian() const { return has_observables_jacobian_; }
  // First of (v_x, v_y, angular rate) in body coordinates, or -1 (not a planar swimmer).
  int body_velocity_observable() const { return body_velocity_observable_; }
  // S of the Z2 symmetry f(S z, t + T/2) = S f(z, t), if the model has one.
  const std::optional<Eigen::VectorXd>& symmetry_sign() const { return symmetry_sign_; }

  // Evaluations; each throws ModelEvaluationError on failure or non-finite output.
  void rhs(double t, const double* z, const double* p, double* f) const;
  void jacobian_state(double t, const double* z, const double* p, double* dfdz) const;
  void jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const;
  void jacobian_time(double t, const double* z, const double* p, double* dfdt) const;
  void observables(double t, const double* z, const double* p, double* g) const;
  // dg/dz, observable_count x n; throws Error when the plugin does not give it.
  void observables_jacobian_state(double t, const double* z, const double* p, double* dgdz) const;
  // Any subset at once (null pointers: not needed): one call of the plugin's evaluation, which
  // shares the work between f and its Jacobians.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, double* dfdp,
                double* dfdt) const;
  // The same with df/dp reduced to its column `parameter` (n entries), as continuation in that
  // parameter needs it: the plugin is asked for that column only.
  void evaluate(double t, const double* z, const double* p, double* f, double* dfdz, int parameter,
                double* dfdp_column, double* dfdt) const;

  // Eigen conveniences.
  Eigen::VectorXd rhs(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const;
  Eigen::MatrixXd jacobian_state(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const;
  Eigen::MatrixXd jacobian_parameters(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const;
  Eigen::VectorXd observables(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const;
  Eigen::MatrixXd observables_jacobian_state(double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) const;

 private:
  // One call of the plugin's evaluate, every non-null output checked to be finite.
  void call(const char* what, double t, const double* z, const double* p, const int64_t* columns,
            size_t column_count, double* f, double* dfdz, double* dfdp, double* dfdt, double* g,
            double* dgdz) const;
  [[noreturn]] void fail(const char* call, double t, const double* z, const double* p,
                         const std::string& why) const;
  // Throws ModelEvaluationError for a failed status or a non-finite entry of out, naming
  // "call (output)" (or just one of them when the other is empty or null).
  void check(int status, const char* call, const char* output, double t, const double* z, const double* p,
             const double* out, int count) const;

  std::shared_ptr<PluginLibrary> library_;
  const swimcont_model_table* table_;
  swimcont_model_instance* instance_ = nullptr;
  std::vector<int64_t> option_values_;  // what created instance_ (clone)
  std::string name_;
  std::string path_;  // the plugin's file, or what built the table in this process
  int n_ = 0, np_ = 0, ng_ = 0;
  std::vector<std::string> state_names_;
  std::vector<ParameterInfo> parameters_;
  std::vector<ObservableInfo> observables_;
  ModelKind kind_ = ModelKind::forced;
  int frequency_parameter_ = -1;
  std::vector<AngleState> angle_states_;
  int orientation_state_ = -1;
  int body_velocity_observable_ = -1;
  std::optional<Eigen::VectorXd> symmetry_sign_;
  std::optional<BodyGeometry> body_;
  bool has_observables_jacobian_ = false;
  std::vector<int64_t> all_parameter_columns_;  // 0 .. parameter_count - 1: the whole df/dp
};

}  // namespace swimcont

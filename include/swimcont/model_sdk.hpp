// swimcont model SDK: write a model as one C++ class, export it with SWIMCONT_EXPORT_MODEL.
//
// As in Ceres' AutoDiffCostFunction, the user writes one scalar-templated right-hand side
// and the SDK derives exact Jacobians by automatic differentiation (Eigen's AutoDiffScalar);
// analytic Jacobians, where the class provides them, take precedence. Throwing from any
// member means "cannot evaluate here": the message reaches swimcont through last_error.
//
//   struct Duffing {
//     static constexpr const char* name = "duffing";
//     static constexpr const char* description = "x'' + c x' + k x + b x^3 = A cos(omega t)";
//     explicit Duffing(const std::vector<int64_t>& options) {}
//     swimcont::sdk::ModelDescription describe() const;              // states, parameters, ...
//     template <class S> void rhs(const S& t, const S* z, const S* p, S* f) const;
//     template <class S> void observables(const S& t, const S* z, const S* p, S* g) const;  // optional
//     static std::vector<swimcont::sdk::Option> options();           // optional
//     // optional analytic overrides, plain doubles, column-major outputs:
//     void jacobian_state(double t, const double* z, const double* p, double* dfdz) const;
//     void jacobian_parameters(double t, const double* z, const double* p, double* dfdp) const;
//     void jacobian_time(double t, const double* z, const double* p, double* dfdt) const;
//     // optional: all at once, sharing work; a null output pointer means "not needed"
//     void evaluate(double t, const double* z, const double* p, double* f, double* dfdz,
//                   double* dfdp, double* dfdt) const;
//     // optional: the same with only the column df/dp[parameter] (what continuation needs);
//     // without it the SDK takes the column from jacobian_parameters, or differentiates in
//     // that one parameter only
//     void evaluate_parameter(double t, const double* z, const double* p, int64_t parameter,
//                             double* f, double* dfdz, double* dfdp_column, double* dfdt) const;
//   };
//   SWIMCONT_EXPORT_MODEL(Duffing)
#pragma once

#include <swimcont/model_abi.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace swimcont::sdk {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Option {
  std::string name;
  int64_t default_value = 0;
  std::string doc;
  int64_t min_value = std::numeric_limits<int64_t>::min();
  int64_t max_value = std::numeric_limits<int64_t>::max();
};

struct Parameter {
  std::string name;
  double default_value = 0.0;
  std::string doc;
  double lower = -kInfinity;
  double upper = kInfinity;
  bool lower_open = false;
  bool upper_open = false;
};

struct Observable {
  std::string name;
  std::string doc;
};

struct ModelDescription {
  std::vector<std::string> state_names;
  std::vector<Parameter> parameters;
  std::vector<Observable> observables;
  std::string frequency_parameter = "omega";
  std::string body_velocity_observable;  // first of (v_x, v_y, angular rate), or empty
  std::vector<double> symmetry_sign;     // S of f(S z, t + T/2) = S f(z, t); empty if none
};

namespace detail {

using ADScalar = Eigen::AutoDiffScalar<Eigen::VectorXd>;

inline thread_local std::string last_error_message;

template <class M>
struct Instance {
  M model;
  ModelDescription description;
  std::vector<const char*> state_names;
  std::vector<swimcont_parameter_info> parameters;
  std::vector<swimcont_observable_info> observables;
  swimcont_model_info info{};

  explicit Instance(const std::vector<int64_t>& options) : model(options), description(model.describe()) {
    for (const auto& s : description.state_names) state_names.push_back(s.c_str());
    for (const auto& p : description.parameters)
      parameters.push_back({p.name.c_str(), p.doc.c_str(), p.default_value, p.lower, p.upper,
                            p.lower_open ? 1 : 0, p.upper_open ? 1 : 0});
    for (const auto& o : description.observables) observables.push_back({o.name.c_str(), o.doc.c_str()});
    info.state_dimension = state_names.size();
    info.state_names = state_names.data();
    info.parameter_count = parameters.size();
    info.parameters = parameters.data();
    info.observable_count = observables.size();
    info.observables = observables.data();
    info.frequency_parameter = index_of_parameter(description.frequency_parameter);
    info.body_velocity_observable = index_of_observable(description.body_velocity_observable);
    if (!description.symmetry_sign.empty() && description.symmetry_sign.size() != state_names.size())
      throw std::invalid_argument("symmetry_sign must have one entry per state");
    info.symmetry_sign = description.symmetry_sign.empty() ? nullptr : description.symmetry_sign.data();
  }

  int64_t index_of_parameter(const std::string& name) const {
    for (size_t i = 0; i < description.parameters.size(); ++i)
      if (description.parameters[i].name == name) return static_cast<int64_t>(i);
    throw std::invalid_argument("frequency parameter '" + name + "' is not a parameter of the model");
  }
  int64_t index_of_observable(const std::string& name) const {
    if (name.empty()) return -1;
    for (size_t i = 0; i < description.observables.size(); ++i)
      if (description.observables[i].name == name) return static_cast<int64_t>(i);
    throw std::invalid_argument("body velocity observable '" + name + "' is not an observable");
  }
};

template <class M>
const Instance<M>& self(const swimcont_model_instance* instance) {
  return *reinterpret_cast<const Instance<M>*>(instance);
}

// Runs body() and turns an exception into SWIMCONT_FAILED with its message kept.
template <class F>
int guarded(F&& body) noexcept {
  try {
    body();
    return SWIMCONT_OK;
  } catch (const std::exception& e) {
    last_error_message = e.what();
  } catch (...) {
    last_error_message = "unknown exception";
  }
  return SWIMCONT_FAILED;
}

// Which of (t, z, p) carries the derivative seeds.
enum class Seed { time, state, parameters };

template <class M>
void autodiff_jacobian(const Instance<M>& inst, Seed seed, double t, const double* z, const double* p,
                       double* out) {
  const auto n = static_cast<Eigen::Index>(inst.info.state_dimension);
  const auto np = static_cast<Eigen::Index>(inst.info.parameter_count);
  const Eigen::Index m = seed == Seed::time ? 1 : (seed == Seed::state ? n : np);
  std::vector<ADScalar> zs(n), ps(np), fs(n);
  ADScalar ts(t, Eigen::VectorXd::Zero(m));
  if (seed == Seed::time) ts.derivatives()(0) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    zs[i] = ADScalar(z[i], Eigen::VectorXd::Zero(m));
    if (seed == Seed::state) zs[i].derivatives()(i) = 1.0;
  }
  for (Eigen::Index i = 0; i < np; ++i) {
    ps[i] = ADScalar(p[i], Eigen::VectorXd::Zero(m));
    if (seed == Seed::parameters) ps[i].derivatives()(i) = 1.0;
  }
  inst.model.rhs(ts, zs.data(), ps.data(), fs.data());
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      out[i + j * n] = fs[i].derivatives().size() > j ? fs[i].derivatives()(j) : 0.0;
}

// df/dp[k] alone: automatic differentiation with one seed.
template <class M>
void autodiff_parameter_column(const Instance<M>& inst, double t, const double* z, const double* p, int64_t k,
                               double* out) {
  const auto n = static_cast<Eigen::Index>(inst.info.state_dimension);
  const auto np = static_cast<Eigen::Index>(inst.info.parameter_count);
  std::vector<ADScalar> zs(n), ps(np), fs(n);
  ADScalar ts(t, Eigen::VectorXd::Zero(1));
  for (Eigen::Index i = 0; i < n; ++i) zs[i] = ADScalar(z[i], Eigen::VectorXd::Zero(1));
  for (Eigen::Index i = 0; i < np; ++i) ps[i] = ADScalar(p[i], Eigen::VectorXd::Constant(1, i == k ? 1.0 : 0.0));
  inst.model.rhs(ts, zs.data(), ps.data(), fs.data());
  for (Eigen::Index i = 0; i < n; ++i) out[i] = fs[i].derivatives().size() > 0 ? fs[i].derivatives()(0) : 0.0;
}

template <class M>
struct Table {
  static std::vector<Option>& options() {
    static std::vector<Option> list = [] {
      if constexpr (requires { M::options(); }) return M::options();
      else return std::vector<Option>{};
    }();
    return list;
  }
  static std::vector<swimcont_option_info>& option_infos() {
    static std::vector<swimcont_option_info> list = [] {
      std::vector<swimcont_option_info> out;
      for (const auto& o : options())
        out.push_back({o.name.c_str(), o.doc.c_str(), o.default_value, o.min_value, o.max_value});
      return out;
    }();
    return list;
  }

  static swimcont_model_instance* create(const int64_t* values, char* error, size_t error_size) {
    try {
      std::vector<int64_t> opts(values, values + options().size());
      return reinterpret_cast<swimcont_model_instance*>(new Instance<M>(opts));
    } catch (const std::exception& e) {
      if (error && error_size) std::snprintf(error, error_size, "%s", e.what());
    } catch (...) {
      if (error && error_size) std::snprintf(error, error_size, "unknown exception");
    }
    return nullptr;
  }
  static void destroy(swimcont_model_instance* instance) { delete reinterpret_cast<Instance<M>*>(instance); }
  static const swimcont_model_info* info(const swimcont_model_instance* instance) { return &self<M>(instance).info; }

  static int rhs(const swimcont_model_instance* i, double t, const double* z, const double* p, double* f) {
    return guarded([&] { self<M>(i).model.rhs(t, z, p, f); });
  }
  static int jacobian_state(const swimcont_model_instance* i, double t, const double* z, const double* p,
                            double* out) {
    return guarded([&] {
      const auto& inst = self<M>(i);
      if constexpr (requires { inst.model.jacobian_state(t, z, p, out); }) inst.model.jacobian_state(t, z, p, out);
      else autodiff_jacobian(inst, Seed::state, t, z, p, out);
    });
  }
  static int jacobian_parameters(const swimcont_model_instance* i, double t, const double* z, const double* p,
                                 double* out) {
    return guarded([&] {
      const auto& inst = self<M>(i);
      if constexpr (requires { inst.model.jacobian_parameters(t, z, p, out); })
        inst.model.jacobian_parameters(t, z, p, out);
      else autodiff_jacobian(inst, Seed::parameters, t, z, p, out);
    });
  }
  static int jacobian_time(const swimcont_model_instance* i, double t, const double* z, const double* p,
                           double* out) {
    return guarded([&] {
      const auto& inst = self<M>(i);
      if constexpr (requires { inst.model.jacobian_time(t, z, p, out); }) inst.model.jacobian_time(t, z, p, out);
      else autodiff_jacobian(inst, Seed::time, t, z, p, out);
    });
  }
  static int observables(const swimcont_model_instance* i, double t, const double* z, const double* p,
                         double* g) {
    return guarded([&] {
      const auto& inst = self<M>(i);
      if constexpr (requires { inst.model.observables(t, z, p, g); }) inst.model.observables(t, z, p, g);
    });
  }
  static const char* last_error(const swimcont_model_instance*) { return last_error_message.c_str(); }
  // Combined evaluation: the class's own `evaluate` when it has one, else the pieces above.
  static int evaluate(const swimcont_model_instance* i, double t, const double* z, const double* p, double* f,
                      double* dfdz, double* dfdp, double* dfdt) {
    const auto& inst = self<M>(i);
    if constexpr (requires { inst.model.evaluate(t, z, p, f, dfdz, dfdp, dfdt); }) {
      return guarded([&] { inst.model.evaluate(t, z, p, f, dfdz, dfdp, dfdt); });
    } else {
      int status = SWIMCONT_OK;
      if (f) status |= rhs(i, t, z, p, f);
      if (dfdz && status == SWIMCONT_OK) status |= jacobian_state(i, t, z, p, dfdz);
      if (dfdp && status == SWIMCONT_OK) status |= jacobian_parameters(i, t, z, p, dfdp);
      if (dfdt && status == SWIMCONT_OK) status |= jacobian_time(i, t, z, p, dfdt);
      return status;
    }
  }

  // One parameter column with the rest: the class's own `evaluate_parameter`, else `evaluate`
  // without df/dp and the column from the analytic jacobian_parameters, or by differentiation
  // in that parameter alone.
  static int evaluate_parameter(const swimcont_model_instance* i, double t, const double* z, const double* p,
                                int64_t k, double* f, double* dfdz, double* dfdp_column, double* dfdt) {
    const auto& inst = self<M>(i);
    if (k < 0 || k >= static_cast<int64_t>(inst.info.parameter_count)) {
      last_error_message = "evaluate_parameter: parameter index " + std::to_string(k) + " out of range";
      return SWIMCONT_FAILED;
    }
    if constexpr (requires { inst.model.evaluate_parameter(t, z, p, k, f, dfdz, dfdp_column, dfdt); }) {
      return guarded([&] { inst.model.evaluate_parameter(t, z, p, k, f, dfdz, dfdp_column, dfdt); });
    } else {
      const int status = evaluate(i, t, z, p, f, dfdz, nullptr, dfdt);
      if (status != SWIMCONT_OK || !dfdp_column) return status;
      return guarded([&] {
        if constexpr (requires { inst.model.jacobian_parameters(t, z, p, dfdp_column); }) {
          const size_t n = inst.info.state_dimension;
          std::vector<double> all(n * inst.info.parameter_count);
          inst.model.jacobian_parameters(t, z, p, all.data());
          std::copy(all.begin() + static_cast<std::ptrdiff_t>(n * k), all.begin() + static_cast<std::ptrdiff_t>(n * (k + 1)),
                    dfdp_column);
        } else {
          autodiff_parameter_column(inst, t, z, p, k, dfdp_column);
        }
      });
    }
  }

  static const swimcont_model_table* table() {
    static const swimcont_model_table t = [] {
      swimcont_model_table tab{};
      tab.abi_version = SWIMCONT_MODEL_ABI_VERSION;
      tab.table_size = sizeof(swimcont_model_table);
      tab.name = M::name;
      tab.description = M::description;
      tab.option_count = option_infos().size();
      tab.options = option_infos().data();
      tab.create = &create;
      tab.destroy = &destroy;
      tab.info = &info;
      tab.rhs = &rhs;
      tab.jacobian_state = &jacobian_state;
      tab.jacobian_parameters = &jacobian_parameters;
      tab.jacobian_time = &jacobian_time;
      tab.observables = &Table::observables;
      tab.observables_jacobian_state = nullptr;
      tab.last_error = &last_error;
      tab.evaluate = &evaluate;
      tab.evaluate_parameter = &evaluate_parameter;
      return tab;
    }();
    return &t;
  }
};

}  // namespace detail
}  // namespace swimcont::sdk

// Exports the two C entry points of a plugin for model class M (once per plugin).
#define SWIMCONT_EXPORT_MODEL(M)                                                                   \
  extern "C" __attribute__((visibility("default"))) uint32_t swimcont_model_abi_version(void) {   \
    return SWIMCONT_MODEL_ABI_VERSION;                                                             \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) const swimcont_model_table* swimcont_model_get_table(void) { \
    return ::swimcont::sdk::detail::Table<M>::table();                                             \
  }

// swimcont model SDK (model interface version 2): write a model as one C++ class, export it
// with SWIMCONT_EXPORT_MODEL. docs/plugin-guide.md walks through it.
//
// The class's constructor declares what the model is on an sdk::Declaration: its states,
// parameters and observables by name, each declaration returning the index (a StateId,
// ParameterId, ObservableId) that the right-hand side reads with p[omega], so no index list is
// kept in sync by hand. As in Ceres' AutoDiffCostFunction, the user writes one scalar-templated
// right-hand side and the SDK derives exact Jacobians by automatic differentiation (Eigen's
// AutoDiffScalar; fixed-size derivative vectors for the state dimensions the class lists in
// fixed_state_dimensions); a class may instead answer the whole evaluation itself (evaluate), or
// give an analytic df/dz (jacobian_state). Throwing from any member means "cannot evaluate here": the
// message reaches swimcont through last_error.
//
//   struct Duffing {
//     static constexpr const char* name = "duffing";
//     static constexpr const char* description = "x'' + c x' + k x + b x^3 = A cos(omega t)";
//     static std::vector<swimcont::sdk::Option> options();           // optional
//     static constexpr std::array<int, 1> fixed_state_dimensions{2};   // optional: fast derivatives
//     explicit Duffing(swimcont::sdk::Declaration& d)
//         : x(d.state({.name = "x"})), v(d.state({.name = "v"})),
//           omega(d.parameter({.name = "omega", .default_value = 1.0, .lower = 0.0,
//                              .bounds = swimcont::sdk::Bounds::lower_open, .doc = "forcing frequency"})),
//           ... {
//       d.forced(omega);                   // or d.autonomous()
//       d.symmetry({-1.0, -1.0});          // optional
//     }
//     template <class S> void rhs(const S& t, const S* z, const S* p, S* f) const;
//     template <class S> void observables(const S& t, const S* z, const S* p, S* g) const;  // optional
//     // optional analytic overrides, plain doubles, column-major outputs:
//     void jacobian_state(double t, const double* z, const double* p, double* dfdz) const;
//     void evaluate(const swimcont_evaluation& e) const;   // everything asked for, null = not needed
//     swimcont::sdk::StateId x, v;
//     swimcont::sdk::ParameterId omega, ...;
//   };
//   SWIMCONT_EXPORT_MODEL(Duffing)
#pragma once

#include <swimcont/model_abi.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swimcont::sdk {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Which ends of a parameter's range are open (swimcont_bound_flags).
enum class Bounds : uint32_t {
  closed = SWIMCONT_BOUNDS_CLOSED,
  lower_open = SWIMCONT_LOWER_OPEN,
  upper_open = SWIMCONT_UPPER_OPEN,
  open = SWIMCONT_LOWER_OPEN | SWIMCONT_UPPER_OPEN
};

// A structural option (integer, fixed per instance), declared by the static options().
struct Option {
  std::string name;
  int64_t default_value = 0;
  std::string doc{};
  int64_t min_value = std::numeric_limits<int64_t>::min();
  int64_t max_value = std::numeric_limits<int64_t>::max();
};

// A state; angle_period > 0 makes it an angle state (identified modulo angle_period, 2 pi for
// an angle).
struct State {
  std::string name;
  double angle_period = 0.0;
};

// A continuous parameter: default, range [lower, upper] (ends open as `bounds` says), unit, doc.
struct Parameter {
  std::string name;
  double default_value = 0.0;
  double lower = -kInfinity;
  double upper = kInfinity;
  Bounds bounds = Bounds::closed;
  std::string unit{};
  std::string doc{};
};

struct Observable {
  std::string name;
  std::string doc{};
};

// The index of a declared state, parameter or observable: p[omega] reads the parameter.
template <class Tag>
struct Index {
  int value = -1;
  constexpr operator std::size_t() const { return static_cast<std::size_t>(value); }
  constexpr bool valid() const { return value >= 0; }
};
using StateId = Index<struct StateTag>;
using ParameterId = Index<struct ParameterTag>;
using ObservableId = Index<struct ObservableTag>;

// coefficient * z[state] in a link angle.
struct AngleTerm {
  StateId state;
  double coefficient = 1.0;
};

// One link of the body (swimcont_body_link): absolute angle = pose * theta + sum of the terms.
struct BodyLink {
  double length = 1.0;
  double pose = 1.0;
  std::vector<AngleTerm> terms{};
};

// What a model class declares in its constructor.
class Declaration {
 public:
  Declaration(const std::vector<Option>& options, const std::vector<int64_t>& values)
      : options_(options), values_(values) {}

  // The value of a structural option, by name; throws for a name options() does not declare.
  int64_t option(std::string_view name) const {
    for (size_t i = 0; i < options_.size(); ++i)
      if (options_[i].name == name) return values_.at(i);
    throw std::invalid_argument("option '" + std::string(name) + "' is not declared by options()");
  }

  StateId state(State s) {
    states_.push_back(std::move(s));
    return StateId{static_cast<int>(states_.size()) - 1};
  }
  ParameterId parameter(Parameter p) {
    parameters_.push_back(std::move(p));
    return ParameterId{static_cast<int>(parameters_.size()) - 1};
  }
  ObservableId observable(Observable o) {
    observables_.push_back(std::move(o));
    return ObservableId{static_cast<int>(observables_.size()) - 1};
  }

  // Forced by p[frequency] (period 2 pi / omega), or autonomous; one of the two is required.
  void forced(ParameterId frequency) {
    kind_ = SWIMCONT_MODEL_FORCED;
    frequency_ = frequency;
  }
  void autonomous() {
    kind_ = SWIMCONT_MODEL_AUTONOMOUS;
    frequency_ = ParameterId{};
  }
  // The state that is the body orientation theta (pose measures start from it).
  void orientation(StateId s) { orientation_ = s; }
  // The first of three consecutive observables (v_x, v_y, angular rate) in body coordinates.
  void body_velocity(ObservableId first) { body_velocity_ = first; }
  // S of f(S z, t + T/2) = S f(z, t): one sign per state.
  void symmetry(std::vector<double> sign) { symmetry_ = std::move(sign); }
  // The body for figures: links head first, the pose origin at the centre of links[reference].
  void body(std::vector<BodyLink> links, int reference) {
    body_ = std::move(links);
    reference_link_ = reference;
  }
  // The class's evaluate fills dgdz (set automatically for templated observables).
  void provides_observables_jacobian() { observables_jacobian_ = true; }

  // Look-up by name of what was declared; throws naming the unknown name.
  ParameterId parameter_index(std::string_view name) const {
    return ParameterId{find(parameters_, name, "parameter")};
  }
  StateId state_index(std::string_view name) const { return StateId{find(states_, name, "state")}; }
  ObservableId observable_index(std::string_view name) const {
    return ObservableId{find(observables_, name, "observable")};
  }

  const std::vector<State>& states() const { return states_; }
  const std::vector<Parameter>& parameters() const { return parameters_; }
  const std::vector<Observable>& observables() const { return observables_; }
  uint32_t kind() const { return kind_; }
  ParameterId frequency() const { return frequency_; }
  StateId orientation() const { return orientation_; }
  ObservableId body_velocity() const { return body_velocity_; }
  const std::vector<double>& symmetry() const { return symmetry_; }
  const std::vector<BodyLink>& body() const { return body_; }
  int reference_link() const { return reference_link_; }
  bool observables_jacobian() const { return observables_jacobian_; }

 private:
  template <class T>
  static int find(const std::vector<T>& list, std::string_view name, const char* what) {
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i].name == name) return static_cast<int>(i);
    throw std::invalid_argument(std::string(what) + " '" + std::string(name) + "' is not declared");
  }

  const std::vector<Option>& options_;
  std::vector<int64_t> values_;
  std::vector<State> states_;
  std::vector<Parameter> parameters_;
  std::vector<Observable> observables_;
  uint32_t kind_ = 0;
  ParameterId frequency_;
  StateId orientation_;
  ObservableId body_velocity_;
  std::vector<double> symmetry_;
  std::vector<BodyLink> body_;
  int reference_link_ = -1;
  bool observables_jacobian_ = false;
};

namespace detail {

// Three kinds of forward-mode scalar, the fastest that fits (the results are identical: each
// direction's arithmetic is the same):
//  - fixed size (FixedADScalar<D>): D derivative directions known at compile time, for the state
//    dimensions a class lists in fixed_state_dimensions; the derivative loops unroll and nothing
//    is checked or resized at run time (docs/plugin-guide.md, "Fast derivatives");
//  - bounded (up to kBoundedDirections): the derivative vector lives inside the scalar (Eigen's
//    fixed maximum size), so no heap allocation per operation, but sizes are run-time values;
//  - dynamic (ADScalar): any number of directions, one heap allocation per operation.
using ADScalar = Eigen::AutoDiffScalar<Eigen::VectorXd>;
inline constexpr int kBoundedDirections = 16;
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kBoundedDirections, 1>;
using BoundedADScalar = Eigen::AutoDiffScalar<BoundedVector>;
template <int D>
using FixedADScalar = Eigen::AutoDiffScalar<Eigen::Matrix<double, D, 1>>;

inline thread_local std::string last_error_message;

template <class M>
concept TemplatedRhs = requires(const M& m, const ADScalar& t, const ADScalar* z, ADScalar* f) {
  m.rhs(t, z, z, f);
};
template <class M>
concept TemplatedObservables = requires(const M& m, const ADScalar& t, const ADScalar* z, ADScalar* g) {
  m.observables(t, z, z, g);
};
template <class M>
concept OwnEvaluate = requires(const M& m, const swimcont_evaluation& e) { m.evaluate(e); };
template <class M>
concept AnalyticStateJacobian = requires(const M& m, double t, const double* z, double* out) {
  m.jacobian_state(t, z, z, out);
};

// The state dimensions class M lists in `static constexpr std::array<int, K>
// fixed_state_dimensions` (none if it lists none).
template <class M>
constexpr auto fixed_state_dimensions() {
  if constexpr (requires { M::fixed_state_dimensions; }) return M::fixed_state_dimensions;
  else return std::array<int, 0>{};
}

// The requests that get fixed-size derivatives, as extra directions on top of the n states:
// df/dz alone (0), with df/dt or one parameter column (1), with both (2: what continuation asks
// at every collocation point, docs/theory.md, section 4). Other requests use the bounded or
// dynamic scalar.
inline constexpr int kFixedExtraDirections = 3;

template <class M>
struct Instance {
  Declaration declaration;
  M model;
  std::vector<std::string> state_name_storage;
  std::vector<const char*> state_names;
  std::vector<swimcont_parameter_info> parameters;
  std::vector<swimcont_observable_info> observables;
  std::vector<swimcont_angle_state> angle_states;
  std::vector<std::vector<swimcont_angle_term>> link_terms;
  std::vector<swimcont_body_link> links;
  swimcont_body_geometry body{};
  swimcont_model_info info{};

  Instance(const std::vector<Option>& options, const std::vector<int64_t>& values)
      : declaration(options, values), model(declaration) {
    static_assert(OwnEvaluate<M> || TemplatedRhs<M>,
                  "a model class needs a scalar-templated rhs or its own evaluate(const swimcont_evaluation&)");
    const Declaration& d = declaration;
    for (size_t i = 0; i < d.states().size(); ++i) {
      state_names.push_back(d.states()[i].name.c_str());
      if (d.states()[i].angle_period != 0.0)
        angle_states.push_back({static_cast<int64_t>(i), d.states()[i].angle_period});
    }
    for (const auto& p : d.parameters())
      parameters.push_back({p.name.c_str(), p.default_value, p.lower, p.upper, static_cast<uint32_t>(p.bounds),
                            p.unit.c_str(), p.doc.c_str()});
    for (const auto& o : d.observables()) observables.push_back({o.name.c_str(), o.doc.c_str()});
    if (d.kind() == 0) throw std::invalid_argument("the model declares neither forced(frequency) nor autonomous()");
    for (const int n : fixed_state_dimensions<M>())
      if (n < 1) throw std::invalid_argument("fixed_state_dimensions lists " + std::to_string(n) + ": each must be >= 1");
    if (!d.symmetry().empty() && d.symmetry().size() != d.states().size())
      throw std::invalid_argument("symmetry() needs one sign per state: " + std::to_string(d.symmetry().size()) +
                                  " signs for " + std::to_string(d.states().size()) + " states");
    info.kind = d.kind();
    info.flags = (d.observables_jacobian() || (!OwnEvaluate<M> && TemplatedObservables<M>))
                     ? SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN
                     : SWIMCONT_MODEL_NO_FLAGS;
    info.state_dimension = state_names.size();
    info.state_names = state_names.data();
    info.parameter_count = parameters.size();
    info.parameters = parameters.data();
    info.observable_count = observables.size();
    info.observables = observables.data();
    info.frequency_parameter = d.frequency().value;
    info.angle_state_count = angle_states.size();
    info.angle_states = angle_states.data();
    info.orientation_state = d.orientation().value;
    info.body_velocity_observable = d.body_velocity().value;
    info.symmetry_sign = d.symmetry().empty() ? nullptr : d.symmetry().data();
    if (!d.body().empty()) {
      for (const auto& link : d.body()) {
        std::vector<swimcont_angle_term> terms;
        for (const auto& term : link.terms) terms.push_back({term.state.value, term.coefficient});
        link_terms.push_back(std::move(terms));
      }
      for (size_t i = 0; i < d.body().size(); ++i)
        links.push_back({d.body()[i].length, d.body()[i].pose, link_terms[i].size(),
                         link_terms[i].empty() ? nullptr : link_terms[i].data()});
      body = {links.size(), links.data(), d.reference_link()};
      info.body = &body;
    }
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

template <class AD>
double derivative(const AD& x, Eigen::Index j) {
  return x.derivatives().size() > j ? x.derivatives()(j) : 0.0;
}

// autodiff_derivatives with the scalar type AD.
template <class AD, class M>
void autodiff_derivatives_with(const Instance<M>& inst, const swimcont_evaluation& e, bool states) {
  using Vector = typename AD::DerType;
  const auto n = static_cast<Eigen::Index>(inst.info.state_dimension);
  const auto np = static_cast<Eigen::Index>(inst.info.parameter_count);
  const Eigen::Index nz = states ? n : 0;
  const Eigen::Index nc = e.dfdp ? static_cast<Eigen::Index>(e.parameter_column_count) : 0;
  const Eigen::Index nt = e.dfdt ? 1 : 0;
  const Eigen::Index m = nz + nc + nt;
  std::vector<AD> zs(n), ps(np), fs(n);
  AD ts(e.t, Vector::Zero(m));
  if (nt) ts.derivatives()(nz + nc) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    zs[i] = AD(e.z[i], Vector::Zero(m));
    if (i < nz) zs[i].derivatives()(i) = 1.0;
  }
  for (Eigen::Index i = 0; i < np; ++i) ps[i] = AD(e.p[i], Vector::Zero(m));
  for (Eigen::Index j = 0; j < nc; ++j) {
    const int64_t k = e.parameter_columns[j];
    if (k < 0 || k >= np) throw std::out_of_range("parameter column index " + std::to_string(k) + " out of range");
    ps[k].derivatives()(nz + j) = 1.0;
  }
  inst.model.rhs(ts, zs.data(), ps.data(), fs.data());
  for (Eigen::Index i = 0; i < n; ++i) {
    if (e.f) e.f[i] = fs[i].value();
    for (Eigen::Index j = 0; j < nz; ++j) e.dfdz[i + j * n] = derivative(fs[i], j);
    for (Eigen::Index j = 0; j < nc; ++j) e.dfdp[i + j * n] = derivative(fs[i], nz + j);
    if (nt) e.dfdt[i] = derivative(fs[i], nz + nc);
  }
}

// Calls run.template operator()<D>() for the fixed direction count D == m if class M has one
// (the listed dimensions n plus 0 .. kFixedExtraDirections - 1); returns whether it did.
template <class M, class Run, std::size_t... I>
bool with_fixed_directions([[maybe_unused]] Eigen::Index m, Run&& run, std::index_sequence<I...>) {
  [[maybe_unused]] constexpr auto dims = fixed_state_dimensions<M>();
  return ((m == dims[I / kFixedExtraDirections] + static_cast<int>(I % kFixedExtraDirections) &&
           (run.template operator()<dims[I / kFixedExtraDirections] + static_cast<int>(I % kFixedExtraDirections)>(),
            true)) ||
          ...);
}
template <class M, class Run>
bool with_fixed_directions(Eigen::Index m, Run&& run) {
  return with_fixed_directions<M>(
      m, run, std::make_index_sequence<fixed_state_dimensions<M>().size() * kFixedExtraDirections>{});
}

// The derivatives an evaluation asks for, by automatic differentiation of the templated rhs
// in one pass: the seeds are the states (unless the class has an analytic df/dz), then the
// asked parameter columns, then t; fixed-size derivative vectors when the class lists the
// count, else bounded ones when they fit, else dynamic ones. f, when asked, is filled from the
// values of the same pass. Returns false when no derivative was asked for (nothing done).
template <class M>
bool autodiff_derivatives(const Instance<M>& inst, const swimcont_evaluation& e, bool states) {
  const auto m = static_cast<Eigen::Index>((states ? inst.info.state_dimension : 0) +
                                           (e.dfdp ? e.parameter_column_count : 0) + (e.dfdt ? 1 : 0));
  if (m == 0) return false;
  if (with_fixed_directions<M>(m, [&]<int D>() { autodiff_derivatives_with<FixedADScalar<D>>(inst, e, states); }))
    return true;
  if (m <= kBoundedDirections) autodiff_derivatives_with<BoundedADScalar>(inst, e, states);
  else autodiff_derivatives_with<ADScalar>(inst, e, states);
  return true;
}

// dg/dz by automatic differentiation of the templated observables.
template <class AD, class M>
void autodiff_observables_jacobian_with(const Instance<M>& inst, const swimcont_evaluation& e) {
  using Vector = typename AD::DerType;
  const auto n = static_cast<Eigen::Index>(inst.info.state_dimension);
  const auto np = static_cast<Eigen::Index>(inst.info.parameter_count);
  const auto ng = static_cast<Eigen::Index>(inst.info.observable_count);
  std::vector<AD> zs(n), ps(np), gs(ng);
  const AD ts(e.t, Vector::Zero(n));
  for (Eigen::Index i = 0; i < n; ++i) zs[i] = AD(e.z[i], Vector::Unit(n, i));
  for (Eigen::Index i = 0; i < np; ++i) ps[i] = AD(e.p[i], Vector::Zero(n));
  inst.model.observables(ts, zs.data(), ps.data(), gs.data());
  for (Eigen::Index i = 0; i < ng; ++i)
    for (Eigen::Index j = 0; j < n; ++j) e.dgdz[i + j * ng] = derivative(gs[i], j);
}
template <class M>
void autodiff_observables_jacobian(const Instance<M>& inst, const swimcont_evaluation& e) {
  const auto n = static_cast<Eigen::Index>(inst.info.state_dimension);
  if (with_fixed_directions<M>(n, [&]<int D>() { autodiff_observables_jacobian_with<FixedADScalar<D>>(inst, e); }))
    return;
  if (inst.info.state_dimension <= static_cast<size_t>(kBoundedDirections))
    autodiff_observables_jacobian_with<BoundedADScalar>(inst, e);
  else
    autodiff_observables_jacobian_with<ADScalar>(inst, e);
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
      return reinterpret_cast<swimcont_model_instance*>(new Instance<M>(options(), opts));
    } catch (const std::exception& e) {
      if (error && error_size) std::snprintf(error, error_size, "%s", e.what());
    } catch (...) {
      if (error && error_size) std::snprintf(error, error_size, "unknown exception");
    }
    return nullptr;
  }
  static void destroy(swimcont_model_instance* instance) { delete reinterpret_cast<Instance<M>*>(instance); }
  static const swimcont_model_info* info(const swimcont_model_instance* instance) { return &self<M>(instance).info; }
  static const char* last_error(const swimcont_model_instance*) { return last_error_message.c_str(); }

  // The one evaluation: the class's own evaluate when it has one; else g from the double
  // observables, df/dz from the analytic jacobian_state when given, the other derivatives by
  // automatic differentiation with f from its values, and f from the double rhs when no
  // derivative is asked for.
  static int evaluate(const swimcont_model_instance* i, const swimcont_evaluation* e) {
    return guarded([&] {
      const auto& inst = self<M>(i);
      if (e->dfdp && e->parameter_column_count > 0 && !e->parameter_columns)
        throw std::invalid_argument("evaluate: dfdp asked for with parameter_columns NULL");
      if constexpr (OwnEvaluate<M>) {
        inst.model.evaluate(*e);
      } else {
        if (e->g && inst.info.observable_count > 0) {
          if constexpr (requires { inst.model.observables(e->t, e->z, e->p, e->g); })
            inst.model.observables(e->t, e->z, e->p, e->g);
        }
        bool states_by_autodiff = e->dfdz != nullptr;
        if constexpr (AnalyticStateJacobian<M>) {
          if (e->dfdz) inst.model.jacobian_state(e->t, e->z, e->p, e->dfdz);
          states_by_autodiff = false;
        }
        // f comes with the derivatives (the same operations on the values), else from the double rhs.
        if (!autodiff_derivatives(inst, *e, states_by_autodiff) && e->f) inst.model.rhs(e->t, e->z, e->p, e->f);
        if (e->dgdz && inst.info.observable_count > 0) {
          if constexpr (TemplatedObservables<M>) autodiff_observables_jacobian(inst, *e);
          else throw std::logic_error("dg/dz asked for, but the observables are not scalar-templated");
        }
      }
    });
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
      tab.evaluate = &evaluate;
      tab.last_error = &last_error;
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

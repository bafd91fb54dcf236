// libFuzzer target for the plugin table validation (core/plugin_loader.hpp): any bytes become a
// model table and an instance description (include/swimcont/model_abi.h) - dimensions, counts,
// names (NULL, empty, duplicated, garbage, too long), defaults and bounds (NaN, inf, reversed),
// indices, signs, kinds, angle states, the orientation state, body geometry, missing function pointers - and go through build_model, the path of every
// loaded plugin without dlopen. Each must give either a model whose description is sane or one
// PluginError (or an Error for the options, or a ModelEvaluationError from the evaluation),
// never a crash, a sanitizer report, a leaked instance or another exception. A table only lies
// about the length of an array when the count is beyond the limits, which validation must check
// before reading. Built by -DSWIMCONT_FUZZ=ON with clang (apps/CMakeLists.txt).
#include "core/errors.hpp"
#include "core/model.hpp"
#include "core/plugin_loader.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace swimcont;

// The description the next create() hands out, and everything its pointers point into.
struct Description {
  std::vector<std::string> strings;  // storage of every name (reserved: pointers stay valid)
  std::vector<const char*> state_names;
  std::vector<swimcont_parameter_info> parameters;
  std::vector<swimcont_observable_info> observables;
  std::vector<double> sign;
  std::vector<swimcont_angle_state> angles;
  std::vector<swimcont_angle_term> terms;
  std::vector<swimcont_body_link> links;
  swimcont_body_geometry body{};
  swimcont_model_info info{};
  bool create_fails = false, info_is_null = false, rhs_nan = false;
};
Description* current = nullptr;

struct Instance {
  const Description* d;
};

swimcont_model_instance* create(const int64_t*, char* error, size_t size) {
  if (current->create_fails) {
    std::snprintf(error, size, "refused by the fuzzed plugin");
    return nullptr;
  }
  return reinterpret_cast<swimcont_model_instance*>(new Instance{current});
}
void destroy(swimcont_model_instance* i) { delete reinterpret_cast<Instance*>(i); }
const Description& of(const swimcont_model_instance* i) { return *reinterpret_cast<const Instance*>(i)->d; }
const swimcont_model_info* info(const swimcont_model_instance* i) {
  return of(i).info_is_null ? nullptr : &of(i).info;
}
void fill(const swimcont_model_instance* i, double* out, size_t count) {
  if (out)
    for (size_t k = 0; k < count; ++k) out[k] = of(i).rhs_nan ? std::nan("") : 0.5;
}
// The one evaluation: every output asked for, sized as model_abi.h says.
int evaluate(const swimcont_model_instance* i, const swimcont_evaluation* e) {
  const size_t n = of(i).info.state_dimension, ng = of(i).info.observable_count;
  fill(i, e->f, n);
  fill(i, e->dfdz, n * n);
  fill(i, e->dfdp, n * e->parameter_column_count);
  fill(i, e->dfdt, n);
  fill(i, e->g, ng);
  fill(i, e->dgdz, ng * n);
  return SWIMCONT_OK;
}
const char* last_error(const swimcont_model_instance*) { return "fuzzed failure"; }

// A name: mostly valid and from a small set (so duplicates happen), else NULL, empty, garbage
// bytes or too long.
const char* fuzz_name(FuzzedDataProvider& in, Description& d) {
  static const char* const pool[] = {"omega", "x", "v", "t", "theta", "A", "c", "k", "vx", "vy", "turn", "phi_1"};
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: return nullptr;
    case 1: d.strings.emplace_back(""); break;
    case 2: d.strings.push_back(in.ConsumeRandomLengthString(12)); break;
    case 3: d.strings.emplace_back(kMaxNameLength + in.ConsumeIntegralInRange<size_t>(0, 2), 'a'); break;
    default: return pool[in.ConsumeIntegralInRange<size_t>(0, sizeof pool / sizeof *pool - 1)];
  }
  return d.strings.back().c_str();
}

double fuzz_double(FuzzedDataProvider& in) {
  static const double special[] = {0.0, 1.0, -1.0, 0.5, 2.0, std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max()};
  if (in.ConsumeBool()) return special[in.ConsumeIntegralInRange<size_t>(0, sizeof special / sizeof *special - 1)];
  return in.ConsumeFloatingPoint<double>();
}

// A count: small (the array is that long), or beyond `limit` over a short array (the lie only
// the limit check can catch).
size_t fuzz_count(FuzzedDataProvider& in, size_t small, size_t limit, bool& beyond) {
  beyond = in.ConsumeIntegralInRange<int>(0, 15) == 0;
  return beyond ? limit + 1 + in.ConsumeIntegralInRange<size_t>(0, 1u << 20) : in.ConsumeIntegralInRange<size_t>(0, small);
}

// Checks what a built model promises: the description as validated.
void check_model(const Model& m) {
  const auto fail = [] { __builtin_trap(); };
  if (m.state_dimension() < 1 || static_cast<size_t>(m.state_dimension()) > kMaxStateDimension) fail();
  const bool forced = m.kind() == ModelKind::forced;
  if (m.parameter_count() < 1 || (forced && (m.frequency_parameter() < 0 || m.frequency_parameter() >= m.parameter_count())) ||
      (!forced && m.frequency_parameter() != -1))
    fail();
  for (const auto& a : m.angle_states())
    if (a.state < 0 || a.state >= m.state_dimension() || !(a.period > 0.0) || !std::isfinite(a.period)) fail();
  if (m.orientation_state() < -1 || m.orientation_state() >= m.state_dimension()) fail();
  if (const auto& body = m.body()) {
    if (body->links.empty() || body->reference_link < 0 || body->reference_link >= static_cast<int>(body->links.size())) fail();
    for (const auto& link : body->links) {
      if (!(link.length > 0.0) || !std::isfinite(link.length) || !std::isfinite(link.pose_coefficient)) fail();
      for (const auto& [state, coefficient] : link.terms)
        if (state < 0 || state >= m.state_dimension() || !std::isfinite(coefficient)) fail();
    }
  }
  std::set<std::string> states(m.state_names().begin(), m.state_names().end());
  if (states.size() != m.state_names().size() || states.count("") || states.count("t")) fail();
  std::set<std::string> parameters;
  for (const auto& p : m.parameters()) {
    const bool infinite_end = std::isinf(p.default_value) && (p.default_value == p.lower || p.default_value == p.upper);
    if (p.name.empty() || !parameters.insert(p.name).second || !(p.admits(p.default_value) || infinite_end)) fail();
  }
  if (forced) {
    const double omega = m.default_parameters()[m.frequency_parameter()];
    if (!(omega > 0.0) || std::isinf(omega)) fail();
  }
  const int b = m.body_velocity_observable();
  if (b != -1 && (b < 0 || b + 3 > m.observable_count())) fail();
  if (m.symmetry_sign())
    for (double s : *m.symmetry_sign())
      if (s != 1.0 && s != -1.0) fail();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  Description d;
  d.strings.reserve(256);  // no reallocation: names point into it
  current = &d;

  // The table.
  swimcont_model_table table{};
  table.abi_version = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeIntegral<uint32_t>() : SWIMCONT_MODEL_ABI_VERSION;
  table.table_size = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeIntegral<uint32_t>()
                                                                 : static_cast<uint32_t>(sizeof table);
  table.name = fuzz_name(in, d);
  table.description = in.ConsumeBool() ? "fuzzed" : nullptr;
  bool options_beyond = false;
  std::vector<swimcont_option_info> options(4);
  table.option_count = fuzz_count(in, 4, kMaxOptionCount, options_beyond);
  for (size_t i = 0; i < (options_beyond ? 4 : table.option_count); ++i) {
    options[i].name = fuzz_name(in, d);
    options[i].doc = in.ConsumeBool() ? "doc" : nullptr;
    options[i].min_value = in.ConsumeIntegralInRange<int64_t>(-3, 3);
    options[i].max_value = in.ConsumeIntegralInRange<int64_t>(-3, 3);
    options[i].default_value = in.ConsumeIntegralInRange<int64_t>(-4, 4);
  }
  table.options = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : options.data();
  const uint8_t missing = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? in.ConsumeIntegral<uint8_t>() : 0;
  table.create = missing & 1 ? nullptr : &create;
  table.destroy = missing & 2 ? nullptr : &destroy;
  table.info = missing & 4 ? nullptr : &info;
  table.evaluate = missing & 8 ? nullptr : &evaluate;
  table.last_error = in.ConsumeBool() ? &last_error : nullptr;

  // The description of the instance.
  swimcont_model_info& info = d.info;
  bool beyond = false;
  info.state_dimension = fuzz_count(in, 6, kMaxStateDimension, beyond);
  d.state_names.resize(beyond ? 2 : info.state_dimension);
  for (auto& s : d.state_names) s = fuzz_name(in, d);
  info.state_names = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.state_names.data();
  info.parameter_count = fuzz_count(in, 6, kMaxParameterCount, beyond);
  d.parameters.resize(beyond ? 2 : info.parameter_count);
  for (auto& p : d.parameters) {
    p.name = fuzz_name(in, d);
    p.doc = in.ConsumeBool() ? "doc" : nullptr;
    p.default_value = fuzz_double(in);
    p.lower = in.ConsumeBool() ? -std::numeric_limits<double>::infinity() : fuzz_double(in);
    p.upper = in.ConsumeBool() ? std::numeric_limits<double>::infinity() : fuzz_double(in);
    p.bounds = in.ConsumeIntegralInRange<uint32_t>(0, 4);
    p.unit = in.ConsumeBool() ? "rad" : nullptr;
  }
  info.parameters = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.parameters.data();
  info.observable_count = fuzz_count(in, 6, kMaxObservableCount, beyond);
  d.observables.resize(beyond ? 2 : info.observable_count);
  for (auto& o : d.observables) o = {fuzz_name(in, d), in.ConsumeBool() ? "doc" : nullptr};
  info.observables = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.observables.data();
  info.kind = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? in.ConsumeIntegralInRange<uint32_t>(0, 3) : SWIMCONT_MODEL_FORCED;
  info.flags = in.ConsumeIntegralInRange<uint32_t>(0, 2);
  info.frequency_parameter = in.ConsumeIntegralInRange<int64_t>(-2, 7);
  info.angle_state_count = fuzz_count(in, 3, info.state_dimension, beyond);
  d.angles.resize(beyond ? 1 : info.angle_state_count);
  for (auto& a : d.angles) a = {in.ConsumeIntegralInRange<int64_t>(-1, 6), in.ConsumeBool() ? 6.283185307179586 : fuzz_double(in)};
  info.angle_states = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.angles.data();
  info.orientation_state = in.ConsumeIntegralInRange<int64_t>(-2, 6);
  if (in.ConsumeBool()) {
    d.terms.resize(4);
    for (auto& term : d.terms) term = {in.ConsumeIntegralInRange<int64_t>(-1, 6), in.ConsumeBool() ? 1.0 : fuzz_double(in)};
    d.links.resize(in.ConsumeIntegralInRange<size_t>(0, 4));
    for (auto& link : d.links)
      link = {in.ConsumeBool() ? 1.0 : fuzz_double(in), in.ConsumeBool() ? 1.0 : fuzz_double(in),
              in.ConsumeIntegralInRange<size_t>(0, 4), in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.terms.data()};
    d.body = {d.links.size(), in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.links.data(),
              in.ConsumeIntegralInRange<int64_t>(-1, 4)};
    info.body = &d.body;
  }
  info.body_velocity_observable = in.ConsumeIntegralInRange<int64_t>(-3, 7);
  if (in.ConsumeBool()) {
    d.sign.resize(d.state_names.size());
    for (auto& s : d.sign) s = in.ConsumeBool() ? (in.ConsumeBool() ? 1.0 : -1.0) : fuzz_double(in);
    info.symmetry_sign = d.sign.data();
  }
  d.create_fails = in.ConsumeIntegralInRange<int>(0, 15) == 0;
  d.info_is_null = in.ConsumeIntegralInRange<int>(0, 15) == 0;
  d.rhs_nan = in.ConsumeBool();

  // Options asked for by a config.
  std::vector<std::pair<std::string, int64_t>> asked;
  const size_t count = in.ConsumeIntegralInRange<size_t>(0, 2);
  for (size_t i = 0; i < count; ++i) {
    const char* name = fuzz_name(in, d);
    asked.emplace_back(name ? name : "", in.ConsumeIntegralInRange<int64_t>(-4, 4));
  }

  try {
    const auto model = build_model(&table, "/fuzz/swimcont_model_fuzz.so", asked);
    check_model(*model);
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(model->state_dimension());
    const Eigen::VectorXd p = model->default_parameters();
    if (model->kind() == ModelKind::forced) (void)model->period(p);
    (void)model->rhs(0.0, z, p);
    (void)model->jacobian_state(0.0, z, p);
    (void)model->jacobian_parameters(0.0, z, p);
    (void)model->observables(0.0, z, p);
    if (model->has_observables_jacobian()) (void)model->observables_jacobian_state(0.0, z, p);
  } catch (const PluginError& e) {
    (void)e.what();  // the table is refused, naming the field
  } catch (const ModelEvaluationError& e) {
    (void)e.what();  // NaN output, reported with the call
  } catch (const Error& e) {
    (void)e.what();  // an option the config asked for that the table lacks or bounds, or create() failed
  }
  current = nullptr;
  return 0;
}

// libFuzzer target for the plugin table validation (core/plugin_loader.hpp): any bytes become a
// model table and an instance description (include/swimcont/model_abi.h) - dimensions, counts,
// names (NULL, empty, duplicated, garbage, too long), defaults and bounds (NaN, inf, reversed),
// indices, signs, missing function pointers - and go through build_model, the path of every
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
int fill(const swimcont_model_instance* i, double* out, size_t count) {
  for (size_t k = 0; k < count; ++k) out[k] = of(i).rhs_nan ? std::nan("") : 0.5;
  return SWIMCONT_OK;
}
size_t n_of(const swimcont_model_instance* i) { return of(i).info.state_dimension; }
int rhs(const swimcont_model_instance* i, double, const double*, const double*, double* f) { return fill(i, f, n_of(i)); }
int jac_z(const swimcont_model_instance* i, double, const double*, const double*, double* j) {
  return fill(i, j, n_of(i) * n_of(i));
}
int jac_p(const swimcont_model_instance* i, double, const double*, const double*, double* j) {
  return fill(i, j, n_of(i) * of(i).info.parameter_count);
}
int jac_t(const swimcont_model_instance* i, double, const double*, const double*, double* j) { return fill(i, j, n_of(i)); }
int obs(const swimcont_model_instance* i, double, const double*, const double*, double* g) {
  return fill(i, g, of(i).info.observable_count);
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
  if (m.parameter_count() < 1 || m.frequency_parameter() < 0 || m.frequency_parameter() >= m.parameter_count()) fail();
  std::set<std::string> states(m.state_names().begin(), m.state_names().end());
  if (states.size() != m.state_names().size() || states.count("") || states.count("t")) fail();
  std::set<std::string> parameters;
  for (const auto& p : m.parameters()) {
    const bool infinite_end = std::isinf(p.default_value) && (p.default_value == p.lower || p.default_value == p.upper);
    if (p.name.empty() || !parameters.insert(p.name).second || !(p.admits(p.default_value) || infinite_end)) fail();
  }
  const double omega = m.default_parameters()[m.frequency_parameter()];
  if (!(omega > 0.0) || std::isinf(omega)) fail();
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
  table.rhs = missing & 8 ? nullptr : &rhs;
  table.jacobian_state = missing & 16 ? nullptr : &jac_z;
  table.jacobian_parameters = missing & 32 ? nullptr : &jac_p;
  table.jacobian_time = missing & 64 ? nullptr : &jac_t;
  table.observables = missing & 128 ? nullptr : &obs;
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
    p.lower_open = in.ConsumeIntegralInRange<int>(-1, 2);
    p.upper_open = in.ConsumeIntegralInRange<int>(-1, 2);
  }
  info.parameters = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.parameters.data();
  info.observable_count = fuzz_count(in, 6, kMaxObservableCount, beyond);
  d.observables.resize(beyond ? 2 : info.observable_count);
  for (auto& o : d.observables) o = {fuzz_name(in, d), in.ConsumeBool() ? "doc" : nullptr};
  info.observables = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : d.observables.data();
  info.frequency_parameter = in.ConsumeIntegralInRange<int64_t>(-2, 7);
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
    (void)model->period(p);
    (void)model->rhs(0.0, z, p);
    (void)model->jacobian_state(0.0, z, p);
    (void)model->observables(0.0, z, p);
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

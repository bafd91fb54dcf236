#include "apps/check_plugin_command.hpp"

#include "apps/command.hpp"
#include "apps/model_config.hpp"
#include "core/errors.hpp"
#include "core/plugin_loader.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>

namespace swimcont::app {

namespace {

// Repeated calls must agree bit for bit; the combined evaluate may share work between f and its
// Jacobians (docs/plugin-guide.md, section 2), so it only has to agree to rounding.
constexpr double kCombinedTolerance = 1e-12;
// f(t + T/2, S z, p) = S f(t, z, p) holds exactly in exact arithmetic; t + T/2 is rounded.
constexpr double kSymmetryTolerance = 1e-10;
// Relative spread of the sampled parameters around their centre (absolute for a zero centre).
constexpr double kParameterSpread = 0.1;
// Finite-difference step relative to max(1, |x|), halved once for the Richardson extrapolation.
constexpr double kRelativeStep = 1e-3;

const char* kind_name(CheckKind kind) {
  switch (kind) {
    case CheckKind::state_jacobian: return "df/dz";
    case CheckKind::parameter_jacobian: return "df/dp";
    case CheckKind::time_jacobian: return "df/dt";
    case CheckKind::observables_jacobian: return "dg/dz";
    case CheckKind::symmetry: return "symmetry";
    case CheckKind::determinism: return "determinism";
    case CheckKind::evaluation: return "evaluation";
  }
  return "?";
}

const char* verdict_name(CheckVerdict v) {
  switch (v) {
    case CheckVerdict::pass: return "PASS";
    case CheckVerdict::fail: return "FAIL";
    case CheckVerdict::skipped: return "SKIP";
  }
  return "?";
}

std::string number(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string vector_text(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  std::ostringstream s;
  s << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s << (i ? ", " : "") << names[static_cast<size_t>(i)] << " = " << number(v[i], 10);
  s << ")";
  return s.str();
}

// Central difference of a vector function of one scalar x, Richardson-extrapolated:
// (4 D(h/2) - D(h)) / 3 has error O(h^4).
template <class F>
Eigen::VectorXd richardson(const F& f, double x, double h) {
  auto central = [&](double step) -> Eigen::VectorXd { return (f(x + step) - f(x - step)) / (2.0 * step); };
  return (4.0 * central(0.5 * h) - central(h)) / 3.0;
}

double step_for(double x) { return kRelativeStep * std::max(1.0, std::abs(x)); }

// Records `error` in `r` if it is the worst so far.
void record(CheckResult& r, double error, const std::string& entry, const CheckPoint& point) {
  if (!r.where || error > r.worst) {
    r.worst = error;
    r.entry = entry;
    r.where = point;
  }
}

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<size_t>(a.size()) * sizeof(double)) == 0;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& reference) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a.data()[i] - reference.data()[i]) / std::max(1.0, std::abs(reference.data()[i])));
  return worst;
}

// Median time of one call in microseconds: batches of calls long enough for the clock.
template <class F>
double median_microseconds(const F& call, int batches) {
  using clock = std::chrono::steady_clock;
  long count = 1;
  for (;;) {
    const auto start = clock::now();
    for (long i = 0; i < count; ++i) call();
    if (clock::now() - start > std::chrono::milliseconds(2) || count >= (1L << 16)) break;
    count *= 2;
  }
  std::vector<double> per_call;
  for (int b = 0; b < batches; ++b) {
    const auto start = clock::now();
    for (long i = 0; i < count; ++i) call();
    per_call.push_back(std::chrono::duration<double, std::micro>(clock::now() - start).count() /
                       static_cast<double>(count));
  }
  std::nth_element(per_call.begin(), per_call.begin() + batches / 2, per_call.end());
  return per_call[static_cast<size_t>(batches / 2)];
}

}  // namespace

bool CheckReport::passed() const {
  return std::none_of(results.begin(), results.end(), [](const CheckResult& r) { return r.verdict == CheckVerdict::fail; });
}

CheckReport check_model(const Model& model, const Eigen::VectorXd& centre, int samples, uint64_t seed,
                        double tolerance) {
  const int n = model.state_dimension(), np = model.parameter_count();
  const auto& pinfo = model.parameters();
  const auto& states = model.state_names();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);

  auto result_of = [](CheckKind kind) {
    CheckResult r;
    r.kind = kind;
    return r;
  };
  CheckResult dz = result_of(CheckKind::state_jacobian), dp = result_of(CheckKind::parameter_jacobian),
              dt = result_of(CheckKind::time_jacobian), dg = result_of(CheckKind::observables_jacobian),
              sym = result_of(CheckKind::symmetry),
              det = result_of(CheckKind::determinism), eval = result_of(CheckKind::evaluation);
  dz.tolerance = dp.tolerance = dt.tolerance = dg.tolerance = tolerance;
  const bool forced = model.kind() == ModelKind::forced;
  const bool check_dg = model.has_observables_jacobian() && model.observable_count() > 0;
  const int ng = model.observable_count();
  sym.tolerance = kSymmetryTolerance;
  det.tolerance = kCombinedTolerance;
  int failed_points = 0;
  std::vector<std::string> parameters_not_differentiated;
  std::optional<CheckPoint> timing_point;

  for (int s = 0; s < samples; ++s) {
    // The point: parameters near the centre and inside their bounds, a time in one period, a
    // state of moderate size.
    CheckPoint at;
    at.sample = s;
    at.p = centre;
    for (int k = 0; k < np; ++k) {
      const double c = centre[k], u = unit(rng);
      if (!std::isfinite(c)) continue;
      const double v = c + kParameterSpread * u * (c != 0.0 ? std::abs(c) : 1.0);
      if (pinfo[static_cast<size_t>(k)].admits(v)) at.p[k] = v;
    }
    // An autonomous model has no period: t is then drawn from [0, 2 pi) (f must not depend on it).
    double period = forced ? model.period(at.p) : 2.0 * std::numbers::pi;
    if (!std::isfinite(period) || period <= 0.0) period = 2.0 * std::numbers::pi;
    at.t = period * fraction(rng);
    at.z.resize(n);
    for (int i = 0; i < n; ++i) at.z[i] = unit(rng);

    try {
      const double t = at.t;
      const Eigen::VectorXd &z = at.z, &p = at.p;
      // 4. Every call, once; the Model throws ModelEvaluationError on failure or non-finite output.
      const Eigen::VectorXd f = model.rhs(t, z, p);
      const Eigen::MatrixXd J = model.jacobian_state(t, z, p);
      const Eigen::MatrixXd P = model.jacobian_parameters(t, z, p);
      Eigen::VectorXd T(n);
      model.jacobian_time(t, z.data(), p.data(), T.data());
      const Eigen::VectorXd g = model.observable_count() > 0 ? model.observables(t, z, p) : Eigen::VectorXd();
      const Eigen::MatrixXd G = check_dg ? model.observables_jacobian_state(t, z, p) : Eigen::MatrixXd();

      // 3. Determinism: the same calls again, bit for bit; the combined evaluate (whole df/dp
      // and each of its columns) against the separate calls.
      const std::pair<const char*, bool> repeats[] = {
          {"rhs", bitwise_equal(model.rhs(t, z, p), f)},
          {"jacobian_state", bitwise_equal(model.jacobian_state(t, z, p), J)},
          {"jacobian_parameters", bitwise_equal(model.jacobian_parameters(t, z, p), P)},
          {"observables", model.observable_count() == 0 || bitwise_equal(model.observables(t, z, p), g)},
          {"observables_jacobian_state", !check_dg || bitwise_equal(model.observables_jacobian_state(t, z, p), G)}};
      for (const auto& [call, equal] : repeats)
        if (!equal && det.verdict != CheckVerdict::fail) {
          det.verdict = CheckVerdict::fail;
          det.detail = std::string("two calls of ") + call + " at the same point differ";
          record(det, 0.0, call, at);
        }
      {
        Eigen::VectorXd f2(n), T2(n), column(n);
        Eigen::MatrixXd J2(n, n), P2(n, np);
        model.evaluate(t, z.data(), p.data(), f2.data(), J2.data(), P2.data(), T2.data());
        const std::pair<std::string, double> differences[] = {{"evaluate: f", relative_difference(f2, f)},
                                                               {"evaluate: df/dz", relative_difference(J2, J)},
                                                               {"evaluate: df/dp", relative_difference(P2, P)},
                                                               {"evaluate: df/dt", relative_difference(T2, T)}};
        for (const auto& [entry, d] : differences) record(det, d, entry, at);
        for (int k = 0; k < np; ++k) {
          model.evaluate(t, z.data(), p.data(), f2.data(), J2.data(), k, column.data(), T2.data());
          record(det, std::max({relative_difference(f2, f), relative_difference(J2, J), relative_difference(T2, T),
                                relative_difference(column, P.col(k))}),
                 "evaluate with the df/dp column of " + pinfo[static_cast<size_t>(k)].name, at);
        }
      }

      // 1. Jacobians against Richardson-extrapolated central differences of f.
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd zz = z;
        const Eigen::VectorXd d = richardson(
            [&](double x) {
              zz[j] = x;
              return model.rhs(t, zz, p);
            },
            z[j], step_for(z[j]));
        for (int i = 0; i < n; ++i)
          record(dz, std::abs(J(i, j) - d[i]) / std::max(1.0, std::abs(d[i])),
                 "d f[" + states[static_cast<size_t>(i)] + "] / d " + states[static_cast<size_t>(j)], at);
      }
      for (int k = 0; k < np; ++k) {
        const ParameterInfo& info = pinfo[static_cast<size_t>(k)];
        double h = step_for(p[k]);
        for (int tries = 0; tries < 20 && !(info.admits(p[k] - h) && info.admits(p[k] + h)); ++tries) h /= 4.0;
        if (!std::isfinite(p[k]) || !(info.admits(p[k] - h) && info.admits(p[k] + h))) {
          if (std::find(parameters_not_differentiated.begin(), parameters_not_differentiated.end(), info.name) ==
              parameters_not_differentiated.end())
            parameters_not_differentiated.push_back(info.name);
          continue;
        }
        Eigen::VectorXd pp = p;
        const Eigen::VectorXd d = richardson(
            [&](double x) {
              pp[k] = x;
              return model.rhs(t, z, pp);
            },
            p[k], h);
        for (int i = 0; i < n; ++i)
          record(dp, std::abs(P(i, k) - d[i]) / std::max(1.0, std::abs(d[i])),
                 "d f[" + states[static_cast<size_t>(i)] + "] / d " + info.name, at);
      }
      {
        const Eigen::VectorXd d = richardson([&](double x) { return model.rhs(x, z, p); }, t, step_for(t));
        for (int i = 0; i < n; ++i)
          record(dt, std::abs(T[i] - d[i]) / std::max(1.0, std::abs(d[i])),
                 "d f[" + states[static_cast<size_t>(i)] + "] / d t", at);
      }
      // dg/dz, one evaluation output in model interface version 2, against differences of g.
      for (int j = 0; check_dg && j < n; ++j) {
        Eigen::VectorXd zz = z;
        const Eigen::VectorXd d = richardson(
            [&](double x) {
              zz[j] = x;
              return model.observables(t, zz, p);
            },
            z[j], step_for(z[j]));
        for (int i = 0; i < ng; ++i)
          record(dg, std::abs(G(i, j) - d[i]) / std::max(1.0, std::abs(d[i])),
                 "d g[" + model.observables()[static_cast<size_t>(i)].name + "] / d " + states[static_cast<size_t>(j)], at);
      }

      // 2. The declared symmetry f(t + T/2, S z, p) = S f(t, z, p) (docs/theory.md, section 5).
      if (const auto& S = model.symmetry_sign()) {
        const Eigen::VectorXd shifted = model.rhs(forced ? t + 0.5 * model.period(p) : t, S->cwiseProduct(z), p);
        const Eigen::VectorXd expected = S->cwiseProduct(f);
        for (int i = 0; i < n; ++i)
          record(sym, std::abs(shifted[i] - expected[i]) / std::max(1.0, std::abs(expected[i])),
                 "f[" + states[static_cast<size_t>(i)] + "]", at);
      }
      ++dz.points, ++dp.points, ++dt.points, ++sym.points, ++det.points, ++eval.points;
      if (check_dg) ++dg.points;
      if (!timing_point) timing_point = at;
    } catch (const std::exception& e) {
      // A throw (ModelEvaluationError: failure or non-finite output) fails this check, naming the point.
      ++failed_points;
      if (eval.verdict != CheckVerdict::fail) {
        eval.verdict = CheckVerdict::fail;
        eval.where = at;
        eval.detail = e.what();
      }
    }
  }

  for (CheckResult* r : {&dz, &dp, &dt, &dg})
    if (r->points > 0 && r->worst > r->tolerance) r->verdict = CheckVerdict::fail;
  if (!check_dg) {
    dg.verdict = CheckVerdict::skipped;
    dg.detail = model.observable_count() == 0 ? "the model has no observables"
                                              : "the model gives no dg/dz (SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN unset)";
  }
  if (!parameters_not_differentiated.empty()) {
    std::string names;
    for (const auto& name : parameters_not_differentiated) names += (names.empty() ? "" : ", ") + name;
    dp.detail = "not differentiated (value not finite or too close to a bound): " + names;
  }
  if (sym.points > 0 && sym.worst > sym.tolerance) sym.verdict = CheckVerdict::fail;
  if (!model.symmetry_sign()) {
    sym.verdict = CheckVerdict::skipped;
    sym.detail = "the model declares no symmetry";
  }
  if (det.points > 0 && det.worst > det.tolerance) det.verdict = CheckVerdict::fail;
  if (failed_points > 0)
    eval.detail = std::to_string(failed_points) + " of " + std::to_string(samples) +
                  " sample points failed; the first: " + eval.detail;
  for (CheckResult* r : {&dz, &dp, &dt, &sym, &det})
    if (r->points == 0 && r->verdict == CheckVerdict::pass) {
      r->verdict = CheckVerdict::skipped;
      r->detail = "no sample point could be evaluated";
    }

  CheckReport report;
  report.results = {dz, dp, dt, dg, sym, det, eval};

  // 5. Timing at the first point that evaluated (reported, not checked).
  if (timing_point) {
    const double t = timing_point->t;
    const double *z = timing_point->z.data(), *p = timing_point->p.data();
    Eigen::VectorXd f(n), T(n), column(n);
    Eigen::MatrixXd J(n, n), P(n, np);
    const int column_index = forced ? model.frequency_parameter() : 0;
    try {
      CheckTiming timing;
      timing.repeats = 11;
      timing.rhs_us = median_microseconds([&] { model.rhs(t, z, p, f.data()); }, timing.repeats);
      timing.rhs_and_state_jacobian_us = median_microseconds(
          [&] { model.evaluate(t, z, p, f.data(), J.data(), nullptr, nullptr); }, timing.repeats);
      timing.full_evaluate_us = median_microseconds(
          [&] { model.evaluate(t, z, p, f.data(), J.data(), P.data(), T.data()); }, timing.repeats);
      timing.parameter_column_us = median_microseconds(
          [&] { model.evaluate(t, z, p, f.data(), J.data(), column_index, column.data(), T.data()); }, timing.repeats);
      report.timing = timing;
    } catch (const std::exception&) {
      // Already evaluated at this point: a throw now is a determinism failure, reported above
      // only if it showed there; the timing is then left out.
    }
  }
  return report;
}

std::string format_report(const Model& model, const CheckReport& report) {
  std::vector<std::string> parameter_names;
  for (const auto& p : model.parameters()) parameter_names.push_back(p.name);
  std::ostringstream out;
  const std::string indent(18, ' ');
  for (const CheckResult& r : report.results) {
    std::string name = kind_name(r.kind);
    name.resize(std::max<size_t>(name.size(), 12), ' ');
    out << verdict_name(r.verdict) << "  " << name;
    switch (r.kind) {
      case CheckKind::state_jacobian:
      case CheckKind::parameter_jacobian:
      case CheckKind::time_jacobian:
      case CheckKind::observables_jacobian:
        if (r.verdict != CheckVerdict::skipped)
          out << "worst error " << number(r.worst, 3) << " in " << r.entry << " (tolerance " << number(r.tolerance)
              << " relative to max(1, |finite difference|)), " << r.points << " points";
        break;
      case CheckKind::symmetry:
        if (r.verdict != CheckVerdict::skipped) {
          out << (model.kind() == ModelKind::forced ? "f(t + T/2, S z, p) = S f(t, z, p), S = (" : "f(t, S z, p) = S f(t, z, p), S = (");
          const auto& S = *model.symmetry_sign();
          for (Eigen::Index i = 0; i < S.size(); ++i) out << (i ? ", " : "") << number(S[i]);
          out << "): worst error " << number(r.worst, 3) << " in " << r.entry << " (tolerance " << number(r.tolerance)
              << " relative to max(1, |S f|)), " << r.points << " points";
        }
        break;
      case CheckKind::determinism:
        if (r.verdict != CheckVerdict::skipped)
          out << "repeated calls bitwise equal" << (r.detail.empty() ? "" : " NOT: " + r.detail)
              << "; combined evaluate vs separate calls: worst difference " << number(r.worst, 3) << " in " << r.entry
              << " (tolerance " << number(r.tolerance) << " relative to max(1, |x|)), " << r.points << " points";
        break;
      case CheckKind::evaluation:
        if (r.verdict == CheckVerdict::pass)
          out << "every evaluation finite and without error at " << r.points << " points";
        else
          out << r.detail;
        break;
    }
    if (r.verdict == CheckVerdict::skipped || (r.kind == CheckKind::parameter_jacobian && !r.detail.empty()))
      out << (r.verdict == CheckVerdict::skipped ? "" : "; ") << r.detail;
    out << "\n";
    if (r.where && !(r.kind == CheckKind::evaluation && r.verdict == CheckVerdict::pass))
      out << indent << "at sample " << r.where->sample << ": t = " << number(r.where->t, 10)
          << ", z = " << vector_text(r.where->z, model.state_names()) << ",\n"
          << indent << "p = " << vector_text(r.where->p, parameter_names) << "\n";
  }
  if (report.timing) {
    const CheckTiming& tm = *report.timing;
    const std::string column =
        model.parameters()[static_cast<size_t>(model.kind() == ModelKind::forced ? model.frequency_parameter() : 0)].name;
    out << "TIME  one evaluation, median of " << tm.repeats << " batches: rhs " << number(tm.rhs_us, 3)
        << " us; rhs + df/dz " << number(tm.rhs_and_state_jacobian_us, 3) << " us; f, df/dz, df/dp, df/dt "
        << number(tm.full_evaluate_us, 3) << " us; f, df/dz, df/d" << column << ", df/dt "
        << number(tm.parameter_column_us, 3) << " us\n";
  }
  std::string failed;
  int count = 0;
  for (const CheckResult& r : report.results)
    if (r.verdict == CheckVerdict::fail) failed += (count++ ? ", " : "") + std::string(kind_name(r.kind));
  if (count == 0)
    out << "result: PASS (" << report.results.size() << " checks)\n";
  else
    out << "result: FAIL (" << count << " of " << report.results.size() << " checks: " << failed << ")\n";
  return out.str();
}

namespace {

// "name=value" of --options / --parameters; UsageError naming the argument otherwise.
std::pair<std::string, std::string> split_assignment(const std::string& flag, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw UsageError(flag + " " + text + ": expected NAME=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

template <class T>
T parse_number(const std::string& flag, const std::string& text, const std::string& value) {
  T out{};
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), out);
  if (ec != std::errc() || end != value.data() + value.size())
    throw UsageError(flag + " " + text + ": '" + value + "' is not " +
                     (std::is_integral_v<T> ? "an integer" : "a number"));
  return out;
}

int check_plugin(const CheckPluginOptions& o) {
  if (o.name.empty() == !o.plugin_file)
    throw UsageError("check-plugin: give a plugin NAME or --plugin-file FILE (exactly one)");
  if (o.samples < 1) throw UsageError("check-plugin --samples: must be at least 1");
  if (!(o.tolerance > 0.0)) throw UsageError("check-plugin --tolerance: must be positive");

  std::shared_ptr<PluginLibrary> library;
  if (o.plugin_file) {
    library = PluginLoader::open_file(*o.plugin_file);
  } else {
    const PluginLoader loader;
    try {
      library = loader.open(o.name);
    } catch (const PluginError& e) {
      const std::string hint = did_you_mean(o.name, available_plugins(loader));
      throw PluginError(e.what() + (hint.empty() ? "" : "\n" + hint.substr(2)));
    }
  }
  const PluginDescription description = PluginLoader::describe(library);
  std::vector<std::pair<std::string, int64_t>> options;
  for (const auto& info : description.options) options.emplace_back(info.name, info.default_value);
  for (const auto& text : o.options) {
    const auto [key, value] = split_assignment("--options", text);
    const std::string name = key;  // clang 14 cannot capture a structured binding
    auto it = std::find_if(options.begin(), options.end(), [&](const auto& e) { return e.first == name; });
    if (it == options.end()) {
      std::string known;
      for (const auto& e : options) known += (known.empty() ? "" : ", ") + e.first;
      throw UsageError("--options " + text + ": model '" + description.name + "' has no option '" + key + "'" +
                       (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
    }
    it->second = parse_number<int64_t>("--options", text, value);
  }
  std::unique_ptr<Model> model;
  try {
    model = PluginLoader::instantiate(library, options);
  } catch (const PluginError&) {
    throw;
  } catch (const Error& e) {
    throw UsageError(std::string("--options: ") + e.what());  // an option out of its range
  }

  Eigen::VectorXd centre = model->default_parameters();
  for (const auto& text : o.parameters) {
    const auto [key, value] = split_assignment("--parameters", text);
    int k = -1;
    try {
      k = model->parameter_index(key);
    } catch (const Error& e) {
      throw UsageError("--parameters " + text + ": " + e.what());
    }
    const double v = parse_number<double>("--parameters", text, value);
    const ParameterInfo& info = model->parameters()[static_cast<size_t>(k)];
    if (!info.admits(v))
      throw UsageError("--parameters " + text + ": outside the admissible range " + info.range_text() + " of '" +
                       info.name + "'");
    centre[k] = v;
  }

  std::ostringstream head;
  head << "check-plugin: model '" << model->name() << "' (" << library->path() << ", model interface version "
       << model->abi_version() << ")\n";
  head << "  options:";
  if (options.empty()) head << " (none)";
  for (size_t i = 0; i < options.size(); ++i) head << (i ? ", " : " ") << options[i].first << " = " << options[i].second;
  auto count = [](int k, const char* noun) { return std::to_string(k) + " " + noun + (k == 1 ? "" : "s"); };
  head << "\n  " << count(model->state_dimension(), "state") << ", " << count(model->parameter_count(), "parameter")
       << ", " << count(model->observable_count(), "observable") << "; " << o.samples << " random points, seed " << o.seed << "\n";
  // What the model declares about its states (docs/plugin-guide.md, angle and orientation states).
  head << "  kind: " << (model->kind() == ModelKind::forced ? "forced" : "autonomous") << "; angle states: ";
  if (model->angle_states().empty()) head << "none";
  for (size_t i = 0; i < model->angle_states().size(); ++i) {
    const AngleState& a = model->angle_states()[i];
    head << (i ? ", " : "") << model->state_names()[static_cast<size_t>(a.state)] << " (period "
         << (std::abs(a.period - 2.0 * std::numbers::pi) < 1e-15 ? std::string("2 pi") : number(a.period)) << ")";
  }
  head << "; orientation state: "
       << (model->orientation_state() >= 0 ? model->state_names()[static_cast<size_t>(model->orientation_state())]
                                            : std::string("none"))
       << "; body geometry: "
       << (model->body() ? std::to_string(model->body()->links.size()) + " links" : std::string("none")) << "\n";
  if (model->kind() == ModelKind::forced)
    head << "  points: t uniform in [0, T), T = 2 pi / " << model->parameters()[model->frequency_parameter()].name;
  else
    head << "  points: t uniform in [0, 2 pi) (autonomous: no period)";
  head << "; z_i uniform in [-1, 1]; p = c (1 + " << kParameterSpread << " u), or " << kParameterSpread
       << " u where c = 0, around c = the defaults";
  if (!o.parameters.empty()) head << " and --parameters";
  head << ", u uniform in [-1, 1], kept inside the bounds\n"
       << "  derivatives against Richardson-extrapolated central differences, step " << kRelativeStep
       << " max(1, |x|)\n\n";
  std::cout << terminal_safe(head.str()) << std::flush;

  const CheckReport report = check_model(*model, centre, o.samples, o.seed, o.tolerance);
  std::cout << terminal_safe(format_report(*model, report)) << std::flush;
  return report.passed() ? kExitSuccess : kExitFailure;
}

}  // namespace

int run_check_plugin(const CheckPluginOptions& options) {
  try {
    return check_plugin(options);
  } catch (...) {
    return report_current_exception();
  }
}

CLI::App* add_check_plugin_subcommand(CLI::App& app, CheckPluginOptions& options) {
  CLI::App* sub = app.add_subcommand(
      "check-plugin",
      "check a model plugin as the in-tree tests do: Jacobians against finite differences, the declared "
      "symmetry, determinism, finite evaluations, and the time of one evaluation");
  sub->add_option("name", options.name, "plugin name, found on the plugin search path");
  sub->add_option_function<std::string>(
      "--plugin-file", [&options](const std::string& file) { options.plugin_file = file; },
      "load the plugin from this shared library instead of by name");
  sub->add_option("--options", options.options, "structural options NAME=INTEGER (repeat, or comma-separated)")
      ->expected(1)
      ->allow_extra_args(false)  // `--options links=3 nlink`: the name is not an option value
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',');
  sub->add_option("--parameters", options.parameters,
                  "parameter values NAME=VALUE the random points are drawn around (repeat, or comma-separated)")
      ->expected(1)
      ->allow_extra_args(false)  // `--options links=3 nlink`: the name is not an option value
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',');
  sub->add_option("--samples", options.samples, "number of random points (default 20)");
  sub->add_option("--seed", options.seed, "seed of the random points (default 1)");
  sub->add_option("--tolerance", options.tolerance,
                  "relative tolerance of the Jacobians, relative to max(1, |entry|) (default 1e-6)");
  return sub;
}

}  // namespace swimcont::app

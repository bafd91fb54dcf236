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

namespace {

// A sample point: parameters near the centre and inside their bounds, a time in one period, a
// state of moderate size. The draws are made in this order (the seed reproduces the points).
class PointSampler {
 public:
  PointSampler(const Model& model, const Eigen::VectorXd& centre, uint64_t seed)
      : model_(model), centre_(centre), rng_(seed) {}

  CheckPoint next(int sample) {
    CheckPoint at;
    at.sample = sample;
    at.p = centre_;
    const auto& pinfo = model_.parameters();
    for (int k = 0; k < model_.parameter_count(); ++k) {
      const double c = centre_[k], u = unit_(rng_);
      if (!std::isfinite(c)) continue;
      const double v = c + kParameterSpread * u * (c != 0.0 ? std::abs(c) : 1.0);
      if (pinfo[static_cast<size_t>(k)].admits(v)) at.p[k] = v;
    }
    // An autonomous model has no period: t is then drawn from [0, 2 pi) (f must not depend on it).
    double period = model_.kind() == ModelKind::forced ? model_.period(at.p) : 2.0 * std::numbers::pi;
    if (!std::isfinite(period) || period <= 0.0) period = 2.0 * std::numbers::pi;
    at.t = period * fraction_(rng_);
    at.z.resize(model_.state_dimension());
    for (int i = 0; i < model_.state_dimension(); ++i) at.z[i] = unit_(rng_);
    return at;
  }

 private:
  const Model& model_;
  const Eigen::VectorXd& centre_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0}, fraction_{0.0, 1.0};
};

// Every call of the model once at a point: what the checks compare against. The Model throws
// ModelEvaluationError on failure or non-finite output.
struct PointValues {
  Eigen::VectorXd f, T, g;
  Eigen::MatrixXd J, P, G;
};

// The checks of docs/plugin-guide.md ("check-plugin"), accumulated over the sample points.
class ModelChecker {
 public:
  ModelChecker(const Model& model, double tolerance)
      : model_(model), n_(model.state_dimension()), np_(model.parameter_count()),
        forced_(model.kind() == ModelKind::forced),
        check_dg_(model.has_observables_jacobian() && model.observable_count() > 0) {
    dz_.tolerance = dp_.tolerance = dt_.tolerance = dg_.tolerance = tolerance;
    sym_.tolerance = kSymmetryTolerance;
    det_.tolerance = kCombinedTolerance;
  }

  // Every check at one point; throws what the model throws.
  void check(const CheckPoint& at) {
    const PointValues v = evaluate_all(at);
    check_determinism(at, v);
    check_state_jacobian(at, v);
    check_parameter_jacobian(at, v);
    check_time_jacobian(at, v);
    check_observables_jacobian(at, v);
    check_symmetry(at, v);
    ++dz_.points, ++dp_.points, ++dt_.points, ++sym_.points, ++det_.points, ++eval_.points;
    if (check_dg_) ++dg_.points;
    if (!timing_point_) timing_point_ = at;
  }

  // A point where the model threw fails the evaluation check, naming the first.
  void failed(const CheckPoint& at, const std::exception& e) {
    ++failed_points_;
    if (eval_.verdict != CheckVerdict::fail) {
      eval_.verdict = CheckVerdict::fail;
      eval_.where = at;
      eval_.detail = e.what();
    }
  }

  CheckReport report(int samples) {
    set_verdicts(samples);
    CheckReport report;
    report.results = {dz_, dp_, dt_, dg_, sym_, det_, eval_};
    if (timing_point_) report.timing = time_calls(*timing_point_);
    return report;
  }

 private:
  static CheckResult result_of(CheckKind kind) {
    CheckResult r;
    r.kind = kind;
    return r;
  }
  const std::string& state(int i) const { return model_.state_names()[static_cast<size_t>(i)]; }

  PointValues evaluate_all(const CheckPoint& at) const {
    const double t = at.t;
    const Eigen::VectorXd &z = at.z, &p = at.p;
    PointValues v;
    v.f = model_.rhs(t, z, p);
    v.J = model_.jacobian_state(t, z, p);
    v.P = model_.jacobian_parameters(t, z, p);
    v.T.resize(n_);
    model_.jacobian_time(t, z.data(), p.data(), v.T.data());
    if (model_.observable_count() > 0) v.g = model_.observables(t, z, p);
    if (check_dg_) v.G = model_.observables_jacobian_state(t, z, p);
    return v;
  }

  // The same calls again, bit for bit; the combined evaluate (whole df/dp and each of its
  // columns) against the separate calls, to rounding.
  void check_determinism(const CheckPoint& at, const PointValues& v) {
    const double t = at.t;
    const Eigen::VectorXd &z = at.z, &p = at.p;
    const std::pair<const char*, bool> repeats[] = {
        {"rhs", bitwise_equal(model_.rhs(t, z, p), v.f)},
        {"jacobian_state", bitwise_equal(model_.jacobian_state(t, z, p), v.J)},
        {"jacobian_parameters", bitwise_equal(model_.jacobian_parameters(t, z, p), v.P)},
        {"observables", model_.observable_count() == 0 || bitwise_equal(model_.observables(t, z, p), v.g)},
        {"observables_jacobian_state", !check_dg_ || bitwise_equal(model_.observables_jacobian_state(t, z, p), v.G)}};
    for (const auto& [call, equal] : repeats)
      if (!equal && det_.verdict != CheckVerdict::fail) {
        det_.verdict = CheckVerdict::fail;
        det_.detail = std::string("two calls of ") + call + " at the same point differ";
        record(det_, 0.0, call, at);
      }
    Eigen::VectorXd f2(n_), T2(n_), column(n_);
    Eigen::MatrixXd J2(n_, n_), P2(n_, np_);
    model_.evaluate(t, z.data(), p.data(), f2.data(), J2.data(), P2.data(), T2.data());
    const std::pair<std::string, double> differences[] = {{"evaluate: f", relative_difference(f2, v.f)},
                                                           {"evaluate: df/dz", relative_difference(J2, v.J)},
                                                           {"evaluate: df/dp", relative_difference(P2, v.P)},
                                                           {"evaluate: df/dt", relative_difference(T2, v.T)}};
    for (const auto& [entry, d] : differences) record(det_, d, entry, at);
    for (int k = 0; k < np_; ++k) {
      model_.evaluate(t, z.data(), p.data(), f2.data(), J2.data(), k, column.data(), T2.data());
      record(det_,
             std::max({relative_difference(f2, v.f), relative_difference(J2, v.J), relative_difference(T2, v.T),
                       relative_difference(column, v.P.col(k))}),
             "evaluate with the df/dp column of " + model_.parameters()[static_cast<size_t>(k)].name, at);
    }
  }

  // d/dz_j at the point of a function of the state (Richardson-extrapolated central differences).
  template <class F>
  static Eigen::VectorXd state_derivative(const CheckPoint& at, int j, const F& of_state) {
    Eigen::VectorXd zz = at.z;
    return richardson(
        [&](double x) {
          zz[j] = x;
          return of_state(zz);
        },
        at.z[j], step_for(at.z[j]));
  }

  // The Jacobians against Richardson-extrapolated central differences of f (and of g).
  void check_state_jacobian(const CheckPoint& at, const PointValues& v) {
    for (int j = 0; j < n_; ++j) {
      const Eigen::VectorXd d = state_derivative(at, j, [&](const Eigen::VectorXd& z) { return model_.rhs(at.t, z, at.p); });
      for (int i = 0; i < n_; ++i)
        record(dz_, std::abs(v.J(i, j) - d[i]) / std::max(1.0, std::abs(d[i])), "d f[" + state(i) + "] / d " + state(j),
               at);
    }
  }

  void check_parameter_jacobian(const CheckPoint& at, const PointValues& v) {
    const Eigen::VectorXd& p = at.p;
    for (int k = 0; k < np_; ++k) {
      const ParameterInfo& info = model_.parameters()[static_cast<size_t>(k)];
      double h = step_for(p[k]);
      for (int tries = 0; tries < 20 && !(info.admits(p[k] - h) && info.admits(p[k] + h)); ++tries) h /= 4.0;
      if (!std::isfinite(p[k]) || !(info.admits(p[k] - h) && info.admits(p[k] + h))) {
        if (std::find(not_differentiated_.begin(), not_differentiated_.end(), info.name) == not_differentiated_.end())
          not_differentiated_.push_back(info.name);
        continue;
      }
      Eigen::VectorXd pp = p;
      const Eigen::VectorXd d = richardson(
          [&](double x) {
            pp[k] = x;
            return model_.rhs(at.t, at.z, pp);
          },
          p[k], h);
      for (int i = 0; i < n_; ++i)
        record(dp_, std::abs(v.P(i, k) - d[i]) / std::max(1.0, std::abs(d[i])), "d f[" + state(i) + "] / d " + info.name,
               at);
    }
  }

  void check_time_jacobian(const CheckPoint& at, const PointValues& v) {
    const Eigen::VectorXd d = richardson([&](double x) { return model_.rhs(x, at.z, at.p); }, at.t, step_for(at.t));
    for (int i = 0; i < n_; ++i)
      record(dt_, std::abs(v.T[i] - d[i]) / std::max(1.0, std::abs(d[i])), "d f[" + state(i) + "] / d t", at);
  }

  // dg/dz, one evaluation output in model interface version 2, against differences of g.
  void check_observables_jacobian(const CheckPoint& at, const PointValues& v) {
    for (int j = 0; check_dg_ && j < n_; ++j) {
      const Eigen::VectorXd d =
          state_derivative(at, j, [&](const Eigen::VectorXd& z) { return model_.observables(at.t, z, at.p); });
      for (int i = 0; i < model_.observable_count(); ++i)
        record(dg_, std::abs(v.G(i, j) - d[i]) / std::max(1.0, std::abs(d[i])),
               "d g[" + model_.observables()[static_cast<size_t>(i)].name + "] / d " + state(j), at);
    }
  }

  // The declared symmetry f(t + T/2, S z, p) = S f(t, z, p) (docs/theory.md, section 5).
  void check_symmetry(const CheckPoint& at, const PointValues& v) {
    const auto& S = model_.symmetry_sign();
    if (!S) return;
    const Eigen::VectorXd shifted =
        model_.rhs(forced_ ? at.t + 0.5 * model_.period(at.p) : at.t, S->cwiseProduct(at.z), at.p);
    const Eigen::VectorXd expected = S->cwiseProduct(v.f);
    for (int i = 0; i < n_; ++i)
      record(sym_, std::abs(shifted[i] - expected[i]) / std::max(1.0, std::abs(expected[i])), "f[" + state(i) + "]", at);
  }

  void set_verdicts(int samples) {
    for (CheckResult* r : {&dz_, &dp_, &dt_, &dg_})
      if (r->points > 0 && r->worst > r->tolerance) r->verdict = CheckVerdict::fail;
    if (!check_dg_) {
      dg_.verdict = CheckVerdict::skipped;
      dg_.detail = model_.observable_count() == 0 ? "the model has no observables"
                                                  : "the model gives no dg/dz (SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN unset)";
    }
    if (!not_differentiated_.empty()) {
      std::string names;
      for (const auto& name : not_differentiated_) names.append(names.empty() ? "" : ", ").append(name);
      dp_.detail = "not differentiated (value not finite or too close to a bound): " + names;
    }
    if (sym_.points > 0 && sym_.worst > sym_.tolerance) sym_.verdict = CheckVerdict::fail;
    if (!model_.symmetry_sign()) {
      sym_.verdict = CheckVerdict::skipped;
      sym_.detail = "the model declares no symmetry";
    }
    if (det_.points > 0 && det_.worst > det_.tolerance) det_.verdict = CheckVerdict::fail;
    if (failed_points_ > 0)
      eval_.detail = std::to_string(failed_points_) + " of " + std::to_string(samples) +
                     " sample points failed; the first: " + eval_.detail;
    for (CheckResult* r : {&dz_, &dp_, &dt_, &sym_, &det_})
      if (r->points == 0 && r->verdict == CheckVerdict::pass) {
        r->verdict = CheckVerdict::skipped;
        r->detail = "no sample point could be evaluated";
      }
  }

  // The cost of each call at the first point that evaluated (reported, not checked).
  std::optional<CheckTiming> time_calls(const CheckPoint& at) const {
    const double t = at.t;
    const double *z = at.z.data(), *p = at.p.data();
    Eigen::VectorXd f(n_), T(n_), column(n_);
    Eigen::MatrixXd J(n_, n_), P(n_, np_);
    const int column_index = forced_ ? model_.frequency_parameter() : 0;
    try {
      CheckTiming timing;
      timing.repeats = 11;
      timing.rhs_us = median_microseconds([&] { model_.rhs(t, z, p, f.data()); }, timing.repeats);
      timing.rhs_and_state_jacobian_us = median_microseconds(
          [&] { model_.evaluate(t, z, p, f.data(), J.data(), nullptr, nullptr); }, timing.repeats);
      timing.full_evaluate_us = median_microseconds(
          [&] { model_.evaluate(t, z, p, f.data(), J.data(), P.data(), T.data()); }, timing.repeats);
      timing.parameter_column_us = median_microseconds(
          [&] { model_.evaluate(t, z, p, f.data(), J.data(), column_index, column.data(), T.data()); }, timing.repeats);
      return timing;
    } catch (const std::exception&) {
      // Already evaluated at this point: a throw now is a determinism failure, reported above
      // only if it showed there; the timing is then left out.
      return std::nullopt;
    }
  }

  const Model& model_;
  const int n_, np_;
  const bool forced_, check_dg_;
  CheckResult dz_ = result_of(CheckKind::state_jacobian), dp_ = result_of(CheckKind::parameter_jacobian),
              dt_ = result_of(CheckKind::time_jacobian), dg_ = result_of(CheckKind::observables_jacobian),
              sym_ = result_of(CheckKind::symmetry), det_ = result_of(CheckKind::determinism),
              eval_ = result_of(CheckKind::evaluation);
  int failed_points_ = 0;
  std::vector<std::string> not_differentiated_;
  std::optional<CheckPoint> timing_point_;
};

}  // namespace

CheckReport check_model(const Model& model, const Eigen::VectorXd& centre, int samples, uint64_t seed,
                        double tolerance) {
  PointSampler sampler(model, centre, seed);
  ModelChecker checker(model, tolerance);
  for (int s = 0; s < samples; ++s) {
    const CheckPoint at = sampler.next(s);
    try {
      checker.check(at);
    } catch (const std::exception& e) {
      checker.failed(at, e);  // ModelEvaluationError: a failure or non-finite output at this point
    }
  }
  return checker.report(samples);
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

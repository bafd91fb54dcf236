#include "continuation/gait_optimisation.hpp"

#include "core/condensation_solver.hpp"
#include "core/errors.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace swimcont {

double gait_measure(const OrbitMeasures& measures, const std::string& name) {
  if (name == kEfficiency) {
    const double power = measures.get("mean_input_power");
    const double speed = measures.get("V_bar");
    return speed * speed / power;
  }
  return measures.get(name);
}

bool has_gait_measure(const Model& model, const std::string& name) {
  const std::vector<std::string> names = orbit_measure_names(model);
  auto known = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  if (name == kEfficiency) return known("V_bar") && known("mean_input_power");
  return name == kMaxMultiplier || known(name);
}

namespace {

// Multipliers of a converged orbit from its period map (docs/theory.md sections 2-5).
FloquetMultipliers multipliers_of(const CollocationSystem& system, const Eigen::VectorXd& u, const Eigen::VectorXd& p) {
  return floquet_multipliers_of_map(system.period_map_jacobian(u, p), system.symmetry() == OrbitSymmetry::half_period);
}

}  // namespace

Eigen::VectorXd gait_measures(const CollocationSystem& system, const Eigen::VectorXd& u, const Eigen::VectorXd& p,
                              const std::vector<std::string>& names) {
  bool amplitudes = false, multipliers = false, others = false;
  for (const auto& n : names) {
    amplitudes = amplitudes || n.starts_with("amplitude_");
    multipliers = multipliers || n == kMaxMultiplier;
    others = others || n != kMaxMultiplier;
  }
  OrbitMeasures m;
  if (others) m = measure_orbit(system, u, p, amplitudes);
  const double largest = multipliers ? multipliers_of(system, u, p).largest_modulus() : 0.0;
  Eigen::VectorXd v(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = names[i] == kMaxMultiplier ? largest : gait_measure(m, names[i]);
  return v;
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Ipopt takes bounds beyond +-1e19 (nlp_lower/upper_bound_inf) as absent.
constexpr double kIpoptInfinity = 2e19;

// How a variable is scaled and bounded (docs/theory.md 11, "Scaling"). Bounds whose width
// exceeds 1e3 times the start's size (or one) count, for the scales, as that wide: a huge bound
// is a "no limit" and says nothing about the size of the variable's changes. A positive variable
// whose bounds span more than three decades is seen by Ipopt as ln x.
struct VariableScale {
  double lower = -kInfinity, upper = kInfinity;  // the user's bounds within the model's range
  const ParameterInfo* info = nullptr;           // the model's own admissible range
  double width = kInfinity;                      // the effective width (infinite: none given)
  bool log = false;
  double step_limit = kInfinity;  // largest change from the current iterate per trial point, in Ipopt's coordinate

  static VariableScale of(const ParameterInfo& info, double lower, double upper, double start) {
    VariableScale v;
    v.info = &info;
    v.lower = std::max(lower, info.lower);
    v.upper = std::min(upper, info.upper);
    const double size = 1e3 * std::max(1.0, std::abs(start));
    v.width = std::isfinite(upper - lower) ? std::min(upper - lower, size) : kInfinity;
    v.log = v.lower > 0 && !(v.upper <= 1e3 * v.lower);
    // A trust region per trial point (refused points are evaluation errors: Ipopt shortens its
    // step): a factor of 10 in a log-scaled variable, half the effective width otherwise.
    v.step_limit = v.log ? std::log(10.0) : 0.5 * std::min(v.width, size);
    return v;
  }
  bool admits(double x) const { return x >= lower && x <= upper && (!info || info->admits(x)); }
  double to_ipopt(double x) const { return log ? std::log(x) : x; }
  // Clipped into the bounds: exp(ln x) may differ from x in the last bit.
  double from_ipopt(double y) const { return std::clamp(log ? std::exp(y) : y, lower, upper); }
  double dx_dy(double x) const { return log ? x : 1.0; }
  double ipopt_lower() const { return log ? std::log(lower) : lower; }
  double ipopt_upper() const { return log ? (std::isfinite(upper) ? std::log(upper) : kInfinity) : upper; }
  // The variable's typical size at x: the scale of its difference quotients and of the
  // optimality check.
  double typical(double x) const {
    if (log) return std::abs(x);
    return std::isfinite(width) ? std::max(std::abs(x), 0.01 * width) : std::max(std::abs(x), 1.0);
  }
  // The range Ipopt sees, for the objective's scale (infinite without bounds).
  double ipopt_range() const { return log ? ipopt_upper() - ipopt_lower() : width; }
};

// The orbit at one point x of the reduced problem, with the measures' values and, once
// differentiate() ran, their gradients in x.
struct OrbitAt {
  Eigen::VectorXd x, p, u;
  Eigen::VectorXd values;  // one per measure
  bool differentiated = false;
  Eigen::MatrixXd sensitivities;  // du/dx: size x variables
  Eigen::MatrixXd gradients;      // d value / dx: measures x variables
};

// J(x) = M(u(x), x) for a list of measures, sharing the orbit solves between them.
class ReducedProblem {
 public:
  ReducedProblem(const CollocationSystem& system, Eigen::VectorXd parameters, std::vector<int> variables,
                 std::vector<std::string> measures, std::vector<VariableScale> scales, NewtonOptions newton,
                 std::function<void(const Eigen::VectorXd&)> observer = {})
      : system_(system), variables_(std::move(variables)), measures_(std::move(measures)), scales_(std::move(scales)),
        newton_(std::move(newton)), observer_(std::move(observer)),
        solver_(make_collocation_linear_solver(newton_.linear_solver, system_)) {
    anchor_.p = std::move(parameters);
  }

  int variable_count() const { return static_cast<int>(variables_.size()); }
  int orbits_solved() const { return orbits_solved_; }
  int refused() const { return refused_; }
  const std::vector<VariableScale>& scales() const { return scales_; }
  const OrbitAt& anchor() const { return anchor_; }

  // Takes a converged orbit as the anchor (the start).
  void set_start(const Eigen::VectorXd& u) {
    anchor_.u = u;
    anchor_.x = variables_of(anchor_.p);
    evaluate(anchor_);
    differentiate(anchor_);
    current_ = anchor_;
  }

  // The orbit at x: Newton from the anchor's first-order prediction u + V (x - x_a), then from
  // the anchor itself. Null when both fail (an evaluation error for Ipopt).
  const OrbitAt* at(const Eigen::VectorXd& x) {
    if (current_ && current_->x == x) return &*current_;
    OrbitAt o;
    o.x = x;
    o.p = anchor_.p;
    for (int k = 0; k < variable_count(); ++k) o.p[variables_[k]] = x[k];
    if (!admissible(o.p)) {  // never evaluate the model outside the bounds (docs/theory.md 11)
      ++refused_;
      return nullptr;
    }
    std::vector<Eigen::VectorXd> guesses{anchor_.u + anchor_.sensitivities * (x - anchor_.x), anchor_.u};
    for (const auto& guess : guesses) {
      o.u = guess;
      ++orbits_solved_;
      if (observer_) observer_(o.p);
      try {
        if (!solve_collocation(system_, o.p, o.u, newton_).converged) continue;
        evaluate(o);
      } catch (const NumericalError&) {
        continue;  // a singular Jacobian on the way
      } catch (const ModelEvaluationError&) {
        continue;  // the model cannot be evaluated there: an evaluation error for Ipopt
      }
      current_ = std::move(o);
      return &*current_;
    }
    return nullptr;
  }

  // The gradients at x; the orbit there becomes the anchor of later trial points.
  const OrbitAt* differentiated_at(const Eigen::VectorXd& x) {
    if (!at(x)) return nullptr;
    if (!current_->differentiated) {
      try {
        differentiate(*current_);
      } catch (const NumericalError&) {
        return nullptr;
      }
    }
    anchor_ = *current_;
    return &*current_;
  }

  Eigen::VectorXd variables_of(const Eigen::VectorXd& p) const {
    Eigen::VectorXd x(variable_count());
    for (int k = 0; k < variable_count(); ++k) x[k] = p[variables_[k]];
    return x;
  }

  Eigen::VectorXd measure_values(const Eigen::VectorXd& u, const Eigen::VectorXd& p) const {
    if (!admissible(p)) throw NumericalError("a measure asked for outside the variables' bounds");
    if (observer_) observer_(p);
    return gait_measures(system_, u, p, measures_);
  }

  bool admissible(const Eigen::VectorXd& p) const {
    for (int k = 0; k < variable_count(); ++k)
      if (!scales_[k].admits(p[variables_[k]])) return false;
    return true;
  }

 private:
  void evaluate(OrbitAt& o) const {
    o.values = measure_values(o.u, o.p);
    o.differentiated = false;
  }

  // Sensitivities V = -r_u^{-1} r_x from one factorisation of the collocation Jacobian, then
  // dM/dx_k = d/dh M(u + h V_k, x + h e_k) at h = 0 by the fourth-order central difference
  // [8 (M(h) - M(-h)) - (M(2h) - M(-2h))] / (12 h), h = 1e-3 of the variable's own scale: the
  // truncation error (h^4 M^(5) / 30) and the round-off (1e-16 |M| / h, times the cancellation
  // inside the measures' quadratures) both stay near 1e-12 relative. (With the second-order
  // difference and h = 1e-5 the round-off left the gradient 1e-9 noisy, and Ipopt stalled there.)
  // Every point of the stencil lies within the bounds: near a bound the one-sided fourth-order
  // difference [-25 M(0) + 48 M(h) - 36 M(2h) + 16 M(3h) - 3 M(4h)] / (12 h) points inwards.
  void differentiate(OrbitAt& o) {
    const int nv = variable_count();
    system_.linearise(o.u, o.p, -1, nullptr, jacobian_, residual_);
    if (!analysed_) {
      solver_->analyze(jacobian_);
      analysed_ = true;
    }
    solver_->factorize(jacobian_);
    const Eigen::MatrixXd rp = system_.parameter_derivatives(o.u, o.p);
    o.sensitivities.resize(system_.size(), nv);
    for (int k = 0; k < nv; ++k) o.sensitivities.col(k) = solver_->solve(-rp.col(variables_[k]));
    o.gradients.resize(static_cast<Eigen::Index>(measures_.size()), nv);
    for (int k = 0; k < nv; ++k) {
      const VariableScale& v = scales_[k];
      double h = 1e-3 * std::max(v.typical(o.x[k]), 1e-12);
      if (std::isfinite(v.upper - v.lower)) h = std::min(h, (v.upper - v.lower) / 8);
      auto displaced = [&](double step) {
        Eigen::VectorXd p = o.p;
        p[variables_[k]] += step;
        return measure_values(o.u + step * o.sensitivities.col(k), p);
      };
      auto inside = [&](double step) { return v.admits(o.x[k] + step); };
      for (int tries = 0;; ++tries, h /= 4) {
        if (inside(-2 * h) && inside(2 * h)) {
          o.gradients.col(k) =
              (8.0 * (displaced(h) - displaced(-h)) - (displaced(2 * h) - displaced(-2 * h))) / (12.0 * h);
          break;
        }
        const double d = inside(4 * h) ? 1.0 : (inside(-4 * h) ? -1.0 : 0.0);
        if (d != 0.0) {
          o.gradients.col(k) = d *
                               (-25.0 * o.values + 48.0 * displaced(d * h) - 36.0 * displaced(2 * d * h) +
                                16.0 * displaced(3 * d * h) - 3.0 * displaced(4 * d * h)) /
                               (12.0 * h);
          break;
        }
        if (tries > 30) throw NumericalError("no difference stencil fits within the bounds");
      }
    }
    o.differentiated = true;
  }

  const CollocationSystem& system_;
  std::vector<int> variables_;
  std::vector<std::string> measures_;
  std::vector<VariableScale> scales_;
  NewtonOptions newton_;
  std::function<void(const Eigen::VectorXd&)> observer_;
  std::unique_ptr<SparseLinearSolver> solver_;
  bool analysed_ = false;
  Eigen::SparseMatrix<double> jacobian_;
  Eigen::VectorXd residual_;
  OrbitAt anchor_;
  std::optional<OrbitAt> current_;
  int orbits_solved_ = 0;
  int refused_ = 0;
};

// The reduced problem as Ipopt's TNLP: minimise sign * M_0(x), bounds on x and on M_1..M_m,
// with the objective and each constraint scaled by its size at the start (user scaling), so
// that Ipopt's tolerance is relative whatever the measures' units. Ipopt's variables are
// y_k = x_k, or ln x_k for a log-scaled variable (VariableScale).
class GaitNlp : public Ipopt::TNLP {
 public:
  GaitNlp(ReducedProblem& reduced, const GaitOptimisationProblem& problem, double sign, const GaitOptimisationOptions& options,
          const OptimisationCallback& callback, int ntst, int first_iteration, std::vector<OptimisationIterate>& history)
      : reduced_(reduced), problem_(problem), sign_(sign), options_(options), callback_(callback), ntst_(ntst),
        first_iteration_(first_iteration), history_(history) {
    const OrbitAt& start = reduced_.anchor();
    const int nv = reduced_.variable_count();
    // The objective's scale: its value, or its change over 1 % of each variable's range (the
    // effective range: a huge bound would make every gradient look small).
    double size = std::abs(start.values[0]);
    for (int k = 0; k < nv; ++k) {
      const VariableScale& v = reduced_.scales()[k];
      if (std::isfinite(v.ipopt_range()))
        size = std::max(size, 0.01 * v.ipopt_range() * std::abs(start.gradients(0, k) * v.dx_dy(start.x[k])));
    }
    objective_scale_ = size > 0 ? 1.0 / size : 1.0;
    for (size_t i = 0; i < problem_.constraints.size(); ++i) {
      const MeasureConstraint& c = problem_.constraints[i];
      double s = std::abs(start.values[static_cast<Eigen::Index>(i + 1)]);
      if (std::isfinite(c.lower)) s = std::max(s, std::abs(c.lower));
      if (std::isfinite(c.upper)) s = std::max(s, std::abs(c.upper));
      constraint_scales_.push_back(s > 0 ? 1.0 / s : 1.0);
    }
  }

  Ipopt::SolverReturn solver_return = Ipopt::UNASSIGNED;
  Eigen::VectorXd final_x;
  Eigen::VectorXd final_multipliers;  // lambda of the constraints (unscaled)
  int iterations = 0;

  double objective_size() const { return 1.0 / objective_scale_; }
  double constraint_size(size_t i) const { return 1.0 / constraint_scales_[i]; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = reduced_.variable_count();
    m = static_cast<Ipopt::Index>(problem_.constraints.size());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;  // limited-memory quasi-Newton
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    auto bound = [](double v) { return std::isfinite(v) ? v : (v > 0 ? kIpoptInfinity : -kIpoptInfinity); };
    for (Ipopt::Index k = 0; k < n; ++k) {
      x_l[k] = bound(reduced_.scales()[k].ipopt_lower());
      x_u[k] = bound(reduced_.scales()[k].ipopt_upper());
    }
    for (Ipopt::Index i = 0; i < m; ++i) {
      g_l[i] = bound(problem_.constraints[i].lower);
      g_u[i] = bound(problem_.constraints[i].upper);
    }
    return true;
  }

  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index m, Ipopt::Number* g_scaling) override {
    obj_scaling = objective_scale_;
    use_x_scaling = false;
    use_g_scaling = m > 0;
    for (Ipopt::Index i = 0; i < m; ++i) g_scaling[i] = constraint_scales_[i];
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Ipopt::Index k = 0; k < n; ++k) x[k] = reduced_.scales()[k].to_ipopt(reduced_.anchor().x[k]);
    return true;
  }

  // The point x of Ipopt's y, or none beyond the step limit from the current iterate.
  std::optional<Eigen::VectorXd> point_of(Ipopt::Index n, const Ipopt::Number* y) const {
    Eigen::VectorXd x(n);
    const Eigen::VectorXd& anchor = reduced_.anchor().x;
    for (Ipopt::Index k = 0; k < n; ++k) {
      const VariableScale& v = reduced_.scales()[k];
      if (!(std::abs(y[k] - v.to_ipopt(anchor[k])) <= v.step_limit)) return std::nullopt;
      x[k] = v.from_ipopt(y[k]);
    }
    return x;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override {
    const auto point = point_of(n, x);
    const OrbitAt* o = point ? reduced_.at(*point) : nullptr;
    if (!o) return false;
    obj_value = sign_ * o->values[0];
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override {
    const auto point = point_of(n, x);
    const OrbitAt* o = point ? reduced_.differentiated_at(*point) : nullptr;
    if (!o) return false;
    for (Ipopt::Index k = 0; k < n; ++k) grad_f[k] = sign_ * o->gradients(0, k) * reduced_.scales()[k].dx_dy(o->x[k]);
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override {
    const auto point = point_of(n, x);
    const OrbitAt* o = point ? reduced_.at(*point) : nullptr;
    if (!o) return false;
    for (Ipopt::Index i = 0; i < m; ++i) g[i] = o->values[i + 1];
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {  // the dense structure, row by row
      for (Ipopt::Index i = 0, e = 0; i < m; ++i)
        for (Ipopt::Index k = 0; k < n; ++k, ++e) {
          iRow[e] = i;
          jCol[e] = k;
        }
      return true;
    }
    const auto point = point_of(n, x);
    const OrbitAt* o = point ? reduced_.differentiated_at(*point) : nullptr;
    if (!o) return false;
    for (Ipopt::Index i = 0, e = 0; i < m; ++i)
      for (Ipopt::Index k = 0; k < n; ++k, ++e) values[e] = o->gradients(i + 1, k) * reduced_.scales()[k].dx_dy(o->x[k]);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    // Ipopt 3.11 does not pass the iterate; it is the last point whose gradient was evaluated
    // (the convergence check at an iterate needs it before this call).
    const OrbitAt& o = reduced_.anchor();
    OptimisationIterate it;
    it.iteration = first_iteration_ + iter;
    it.ntst = ntst_;
    it.variables = o.x;
    it.objective = o.values[0];
    it.constraints = o.values.tail(o.values.size() - 1);
    it.dual_infeasibility = inf_du;
    it.primal_infeasibility = inf_pr;
    it.orbits_solved = reduced_.orbits_solved();
    history_.push_back(it);
    iterations = iter;
    if (callback_) callback_(it);
    return !(options_.interrupt && options_.interrupt->load());
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    solver_return = status;
    final_x.resize(n);
    for (Ipopt::Index k = 0; k < n; ++k) final_x[k] = reduced_.scales()[k].from_ipopt(x[k]);
    final_multipliers = lambda ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(lambda, m)) : Eigen::VectorXd::Zero(m);
  }


 private:
  ReducedProblem& reduced_;
  const GaitOptimisationProblem& problem_;
  double sign_;
  const GaitOptimisationOptions& options_;
  const OptimisationCallback& callback_;
  int ntst_;
  int first_iteration_;
  std::vector<OptimisationIterate>& history_;
  double objective_scale_ = 1.0;
  std::vector<double> constraint_scales_;
};

const char* solver_return_name(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS: return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED: return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED: return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP: return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY: return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP: return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND: return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES: return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE: return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED: return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION: return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR: return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED: return "UNASSIGNED";
  }
  return "UNKNOWN";
}

struct Checked {
  std::vector<int> variables;
  std::vector<std::string> measures;  // objective first, then the constraints'
  std::vector<VariableScale> scales;
};

}  // namespace

std::span<const FieldRule<GaitOptimisationOptions>> GaitOptimisationOptions::field_rules() {
  using S = GaitOptimisationOptions;
  static const FieldRule<S> rules[] = {
      {"tolerance", &S::tolerance, greater_than(0)},
      {"max_iterations", &S::max_iterations, at_least(1).at_most(100000)},
      {"mesh_tolerance", &S::mesh_tolerance, at_least(0), "0: the mesh stays"},
      {"max_ntst", &S::max_ntst, at_least(2)},
      {"stability_tolerance", &S::stability_tolerance, at_least(0)},
      {"kkt_tolerance", &S::kkt_tolerance, greater_than(0)},
      {"max_restarts", &S::max_restarts, at_least(0)},
  };
  return rules;
}

std::vector<SettingsViolation> GaitOptimisationOptions::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  if (std::string problem = linear_solver_name_problem(newton.linear_solver); !problem.empty())
    out.push_back({"newton.linear_solver", std::move(problem)});
  return out;
}

namespace {

Checked check_problem(const Model& model, const Eigen::VectorXd& p, const GaitOptimisationProblem& problem) {
  Checked c;
  if (problem.variables.empty()) throw Error("the optimisation has no variables");
  for (const auto& v : problem.variables) {
    const int i = model.parameter_index(v.parameter);
    if (std::find(c.variables.begin(), c.variables.end(), i) != c.variables.end())
      throw Error("parameter '" + v.parameter + "' is a variable twice");
    if (!(v.lower < v.upper)) throw Error("the bounds of '" + v.parameter + "' are empty");
    if (!(p[i] >= v.lower && p[i] <= v.upper))
      throw Error("the start " + v.parameter + " = " + std::to_string(p[i]) + " is outside its bounds");
    const ParameterInfo& info = model.parameters()[static_cast<size_t>(i)];
    for (double b : {v.lower, v.upper})
      if (std::isfinite(b) && !info.admits(b))
        throw Error("the bound " + std::to_string(b) + " of '" + v.parameter + "' is outside its admissible range " +
                    info.range_text());
    c.variables.push_back(i);
    c.scales.push_back(VariableScale::of(info, v.lower, v.upper, p[i]));
  }
  c.measures.push_back(problem.objective);
  for (const auto& k : problem.constraints) c.measures.push_back(k.measure);
  for (const auto& m : c.measures)
    if (!has_gait_measure(model, m)) throw Error("model '" + model.name() + "' has no orbit measure '" + m + "'");
  return c;
}

}  // namespace

const char* to_string(OptimisationTermination termination) {
  switch (termination) {
    case OptimisationTermination::optimal: return "optimal";
    case OptimisationTermination::not_optimal: return "not_optimal";
    case OptimisationTermination::max_iterations: return "max_iterations";
    case OptimisationTermination::interrupted: return "interrupted";
    case OptimisationTermination::infeasible: return "infeasible";
    case OptimisationTermination::failed: return "failed";
  }
  return "failed";
}

OptimalityCheck check_optimality(const OptimalityPoint& point, double tolerance) {
  OptimalityCheck c;
  c.tolerance = tolerance;
  const Eigen::Index nv = point.x.size(), nc = point.constraints.size();
  const double size = point.objective_size > 0 ? point.objective_size : 1.0;
  // The gradient of the Lagrangian J + lambda^T c (Ipopt's sign convention).
  Eigen::VectorXd g = point.gradient;
  if (nc > 0) g += point.constraint_gradients.transpose() * point.multipliers;
  c.projected_gradient.resize(nv);
  Eigen::Index worst = -1;
  for (Eigen::Index k = 0; k < nv; ++k) {
    const double s = point.scales[k];
    // -g is the descent direction: it points at the lower bound when g > 0.
    const double distance = g[k] > 0 ? point.x[k] - point.lower[k] : point.upper[k] - point.x[k];
    const double r = std::abs(g[k]) * s / size * std::min(1.0, std::max(distance, 0.0) / s);
    c.projected_gradient[k] = std::isnan(r) ? kInfinity : r;
    if (worst < 0 || c.projected_gradient[k] > c.projected_gradient[worst]) worst = k;
    c.stationarity = std::max(c.stationarity, c.projected_gradient[k]);
  }
  Eigen::Index worst_c = -1, worst_m = -1;
  double complementarity = 0.0;
  for (Eigen::Index i = 0; i < nc; ++i) {
    const double ci = point.constraints[i], si = point.constraint_sizes[i];
    const double violation = std::max({point.constraint_lower[i] - ci, ci - point.constraint_upper[i], 0.0}) / si;
    if (!(violation <= c.feasibility)) {
      c.feasibility = std::isnan(violation) ? kInfinity : violation;
      worst_c = i;
    }
    // lambda > 0 pushes c towards its upper bound, lambda < 0 towards its lower one: a
    // multiplier is allowed only on a bound that holds with equality.
    const double lambda = point.multipliers[i];
    const double distance = lambda > 0 ? point.constraint_upper[i] - ci : ci - point.constraint_lower[i];
    const double m = std::abs(lambda) * std::min(std::max(distance, 0.0), si) / size;
    if (!(m <= complementarity)) {
      complementarity = std::isnan(m) ? kInfinity : m;
      worst_m = i;
    }
  }
  c.complementarity = complementarity;
  c.passed = c.stationarity <= tolerance && c.feasibility <= tolerance && c.complementarity <= tolerance;
  auto text = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  if (c.stationarity > tolerance)
    c.reason = "the projected gradient of variable " + std::to_string(worst + 1) + " is " + text(c.stationarity) +
               " (scaled), above " + text(tolerance);
  else if (c.feasibility > tolerance)
    c.reason = "constraint " + std::to_string(worst_c + 1) + " is violated by " + text(c.feasibility) + " (relative)";
  else if (c.complementarity > tolerance)
    c.reason = "the multiplier of constraint " + std::to_string(worst_m + 1) + " pushes on a bound that is not active (" +
               text(c.complementarity) + ")";
  return c;
}

ReducedObjective reduced_objective(const CollocationSystem& system, Eigen::VectorXd& u, const Eigen::VectorXd& parameters,
                                   const std::vector<int>& variables, const std::string& measure,
                                   const NewtonOptions& newton) {
  if (!solve_collocation(system, parameters, u, newton).converged)
    throw NumericalError("Newton on the collocation equations did not converge");
  std::vector<VariableScale> scales;
  for (int i : variables)
    scales.push_back(VariableScale::of(system.model().parameters()[static_cast<size_t>(i)], -kInfinity, kInfinity, parameters[i]));
  ReducedProblem reduced(system, parameters, variables, {measure}, scales, newton);
  reduced.set_start(u);
  ReducedObjective r;
  r.value = reduced.anchor().values[0];
  r.gradient = reduced.anchor().gradients.row(0).transpose();
  r.sensitivities = reduced.anchor().sensitivities;
  return r;
}

namespace {

// One finer mesh when the estimated error of the orbit is above the tolerance (NTST grown, the
// orbit moved and re-solved); false when the mesh stays.
bool refine_mesh(std::shared_ptr<const CollocationSystem>& system, Eigen::VectorXd& u, const Eigen::VectorXd& p,
                 const GaitOptimisationOptions& options) {
  if (options.mesh_tolerance <= 0) return false;
  const MeshErrorEstimate e = estimate_mesh_error(*system, u);
  if (e.relative_error <= options.mesh_tolerance || system->mesh().ntst() >= options.max_ntst) return false;
  // One step of the shared refinement: capped at the NTST this step asks for, it stops there.
  const int ntst = refined_ntst(*system, e.relative_error, options.mesh_tolerance, options.max_ntst);
  const int before = system->mesh().ntst();
  refine_to_mesh_tolerance(system, u, p, options.mesh_tolerance, ntst, options.newton);
  return system->mesh().ntst() != before;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> configured_ipopt(const GaitOptimisationOptions& options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app->Options()->SetNumericValue("tol", options.tolerance);
  // Near the optimum the objective's decrease falls to its round-off (~1e-14 relative) before
  // the gradient reaches a tight tolerance, and the line search stalls: ten times the tolerance
  // over five iterations is accepted then (Ipopt's "acceptable" level, default 1e-6 over 15).
  app->Options()->SetNumericValue("acceptable_tol", 10 * options.tolerance);
  app->Options()->SetIntegerValue("acceptable_iter", 5);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  // The variables' bounds are the model's admissible range or the user's: never evaluate
  // outside them (Ipopt relaxes bounds by 1e-8 relative by default).
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("honor_original_bounds", "yes");
  if (app->Initialize("") != Ipopt::Solve_Succeeded)  // "": no ipopt.opt from the working folder
    throw Error("Ipopt could not be initialised");
  return app;
}

// Ipopt's return status as a termination, with its message ("" for optimal: set at the end).
std::pair<OptimisationTermination, std::string> termination_of(Ipopt::ApplicationReturnStatus result,
                                                               const GaitOptimisationOptions& options,
                                                               const std::string& ipopt_status) {
  switch (result) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return {OptimisationTermination::optimal, ""};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {OptimisationTermination::max_iterations,
              "Ipopt reached max_iterations = " + std::to_string(options.max_iterations)};
    case Ipopt::User_Requested_Stop: return {OptimisationTermination::interrupted, "interrupted"};
    case Ipopt::Infeasible_Problem_Detected:
      return {OptimisationTermination::infeasible, "the constraints cannot be met (Ipopt: locally infeasible)"};
    default: return {OptimisationTermination::failed, "Ipopt stopped: " + ipopt_status};
  }
}

// What check_optimality needs at the returned point (docs/theory.md 11, "Verdict"): our own
// gradients, in the variables' own scales, the bounds and the constraints with their sizes.
OptimalityPoint optimality_point(const GaitOptimisationProblem& problem, const Checked& checked, const OrbitAt& at,
                                 const GaitNlp& nlp, double sign, double start_size, const GaitOptimum& best) {
  OptimalityPoint point;
  const Eigen::VectorXd& x = at.x;
  const Eigen::Index nv = x.size();
  const size_t nc = problem.constraints.size();
  point.x = x;
  point.lower.resize(nv);
  point.upper.resize(nv);
  point.scales.resize(nv);
  for (Eigen::Index k = 0; k < nv; ++k) {
    point.lower[k] = problem.variables[static_cast<size_t>(k)].lower;
    point.upper[k] = problem.variables[static_cast<size_t>(k)].upper;
    point.scales[k] = std::max(checked.scales[static_cast<size_t>(k)].typical(x[k]), 1e-300);
  }
  point.gradient = sign * best.gradient;
  point.objective_size = std::max(std::abs(best.objective), start_size);
  if (!(point.objective_size > 0)) point.objective_size = nlp.objective_size();
  point.constraints = best.constraint_values;
  point.constraint_lower.resize(static_cast<Eigen::Index>(nc));
  point.constraint_upper.resize(static_cast<Eigen::Index>(nc));
  point.constraint_sizes.resize(static_cast<Eigen::Index>(nc));
  for (size_t i = 0; i < nc; ++i) {
    point.constraint_lower[static_cast<Eigen::Index>(i)] = problem.constraints[i].lower;
    point.constraint_upper[static_cast<Eigen::Index>(i)] = problem.constraints[i].upper;
    point.constraint_sizes[static_cast<Eigen::Index>(i)] = nlp.constraint_size(i);
  }
  point.constraint_gradients = at.gradients.bottomRows(static_cast<Eigen::Index>(nc));
  point.multipliers = nlp.final_multipliers.size() == static_cast<Eigen::Index>(nc)
                          ? nlp.final_multipliers
                          : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nc));
  return point;
}

// The optimum's orbit, measures, multipliers, mesh error and which variables sit at a bound.
void describe_optimum(GaitOptimum& best, const GaitOptimisationProblem& problem, const Checked& checked,
                      const GaitOptimisationOptions& options) {
  const CollocationSystem& system = *best.system;
  if (options.evaluation_observer) options.evaluation_observer(best.parameters);
  best.measures = measure_orbit(system, best.u, best.parameters, true);
  best.multipliers = multipliers_of(system, best.u, best.parameters);
  best.stable = best.multipliers.stable(options.stability_tolerance);
  best.mesh_error = estimate_mesh_error(system, best.u).relative_error;
  // At a bound by the true position, in the variable's effective width (a huge bound does not
  // widen the test).
  const Eigen::VectorXd& x = best.variables;
  for (size_t k = 0; k < problem.variables.size(); ++k) {
    const auto& v = problem.variables[k];
    const double tol = 1e-7 * std::max(1.0, std::isfinite(checked.scales[k].width) ? checked.scales[k].width : 1.0);
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    best.variables_at_bound.push_back(x[i] <= v.lower + tol ? -1 : (x[i] >= v.upper - tol ? 1 : 0));
  }
}

}  // namespace

// Ipopt on the reduced problem (docs/theory.md 11), mesh by mesh: after an optimum whose orbit
// needs a finer mesh, again from there on the finer one; an optimum that fails our own check is
// solved again from where it stands, up to max_restarts times.
GaitOptimum optimise_gait(std::shared_ptr<const CollocationSystem> system, Eigen::VectorXd u, Eigen::VectorXd parameters,
                          const GaitOptimisationProblem& problem, const GaitOptimisationOptions& options,
                          const OptimisationCallback& callback) {
  const Model& model = system->model();
  if (auto violations = options.validate(); !violations.empty()) throw SettingsError(std::move(violations));
  const Checked checked = check_problem(model, parameters, problem);
  GaitOptimum best;
  if (options.evaluation_observer) options.evaluation_observer(parameters);
  if (!solve_collocation(*system, parameters, u, options.newton).converged)
    throw Error("the start orbit does not solve the collocation equations at the start parameters");
  while (refine_mesh(system, u, parameters, options)) {  // a start mesh too coarse for the tolerance
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = configured_ipopt(options);
  double sign = problem.maximise ? -1.0 : 1.0;
  int iterations = 0, restarts = 0;
  OptimisationTermination termination = OptimisationTermination::failed;
  std::string message;
  Eigen::VectorXd x;
  double start_size = 0.0;  // |objective| at the start
  for (int round = 0;; ++round) {
    ReducedProblem reduced(*system, parameters, checked.variables, checked.measures, checked.scales, options.newton,
                           options.evaluation_observer);
    reduced.set_start(u);
    if (round == 0) {
      if (problem.absolute && reduced.anchor().values[0] < 0) sign = -sign;
      start_size = std::abs(reduced.anchor().values[0]);
    }
    auto* nlp_raw =
        new GaitNlp(reduced, problem, sign, options, callback, system->mesh().ntst(), iterations, best.history);
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = nlp_raw;
    const Ipopt::ApplicationReturnStatus result = app->OptimizeTNLP(nlp);
    best.ipopt_status = solver_return_name(nlp_raw->solver_return);
    iterations += nlp_raw->iterations + 1;
    best.orbits_solved += reduced.orbits_solved();
    // The orbit at Ipopt's answer (or, without one, at the last iterate).
    const Eigen::VectorXd answer = nlp_raw->final_x.size() ? nlp_raw->final_x : reduced.anchor().x;
    const OrbitAt* o = reduced.differentiated_at(answer);
    if (!o) o = &reduced.anchor();
    parameters = o->p;
    u = o->u;
    x = o->x;
    std::tie(termination, message) = termination_of(result, options, best.ipopt_status);
    best.gradient = o->gradients.row(0).transpose();
    best.constraint_values = o->values.tail(o->values.size() - 1);
    best.objective = o->values[0];
    // Ipopt's status is not enough (docs/theory.md 11, "Verdict"): the first-order conditions
    // are checked at the returned point.
    best.optimality = check_optimality(optimality_point(problem, checked, *o, *nlp_raw, sign, start_size, best),
                                       options.kkt_tolerance);

    if (termination == OptimisationTermination::optimal && !best.optimality.passed) {
      // A fresh Ipopt solve from the returned point (a new quasi-Newton memory), a few times.
      if (restarts < options.max_restarts) {
        ++restarts;
        continue;
      }
      termination = OptimisationTermination::not_optimal;
      message = "Ipopt reported success (" + best.ipopt_status + ") at a point that is not optimal: " +
                best.optimality.reason;
      break;
    }
    if (termination != OptimisationTermination::optimal || !refine_mesh(system, u, parameters, options)) break;
  }

  if (termination == OptimisationTermination::optimal) message = "optimal (" + best.ipopt_status + ")";
  best.termination = termination;
  best.message = message;
  best.converged = termination == OptimisationTermination::optimal;
  best.iterations = iterations;
  best.parameters = parameters;
  best.variables = x;
  best.system = system;
  best.u = u;
  describe_optimum(best, problem, checked, options);
  return best;
}

}  // namespace swimcont

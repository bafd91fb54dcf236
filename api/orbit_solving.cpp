// solve_orbit: a periodic orbit from a simulated transient refined by Newton on the
// collocation equations (docs/theory.md sections 3-5), and the measures of an orbit.
#include <swimcont/swimcont.hpp>

#include "core/floquet.hpp"
#include "core/orbit_observables.hpp"
#include "core/starting_orbit.hpp"

#include <spdlog/spdlog.h>

#include <optional>

namespace swimcont {

const char* to_string(OrbitStatus status) {
  switch (status) {
    case OrbitStatus::converged: return "converged";
    case OrbitStatus::not_converged: return "not_converged";
    case OrbitStatus::step_budget_exceeded: return "step_budget_exceeded";
    case OrbitStatus::interrupted: return "interrupted";
  }
  return "unknown";
}

std::span<const FieldRule<OrbitSettings>> OrbitSettings::field_rules() {
  using S = OrbitSettings;
  static const FieldRule<S> rules[] = {
      {"transient_periods", &S::transient_periods, at_least(0).at_most(1e6)},
      {"ntst", &S::ntst, at_least(2)},
      {"ncol", &S::ncol, between(2, 7), "Gauss points per interval"},
      {"mesh_tolerance", &S::mesh_tolerance, at_least(0.0)},
      {"max_ntst", &S::max_ntst, at_least(2)},
      {"newton_max_iterations", &S::newton_max_iterations, at_least(1)},
  };
  return rules;
}

std::vector<SettingsViolation> OrbitSettings::validate() const {
  std::vector<SettingsViolation> out;
  check_field_rules(*this, out);
  check_field_rules(integrator, out, "integrator.");
  if (!initial_state.allFinite()) out.push_back({"initial_state", "must be finite"});
  return out;
}

namespace {
// The winding over one period of the trajectory through z0 at t = 0 (docs/theory.md section 12):
// nonzero on an angle state of a rotating gait, whose collocation is then z(1) = z(0) + 2 pi k.
Eigen::VectorXi winding_over_period(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0,
                                    const IntegratorOptions& options) {
  if (model.angle_states().empty()) return Eigen::VectorXi::Zero(model.state_dimension());
  OdeSystem rhs = [&](double t, const double* y, double* dy) { model.rhs(t, y, p.data(), dy); };
  Eigen::VectorXd z = z0;
  if (integrate(rhs, z, {0.0, model.period(p)}, nullptr, options) == IntegrationOutcome::interrupted)
    throw IntegrationInterrupted("the start transient was interrupted");
  return winding_between(model, z0, z);
}
}  // namespace

OrbitSolution solve_orbit(const Model& model, const Eigen::VectorXd& parameters, const OrbitSettings& settings) {
  std::vector<SettingsViolation> violations = settings.validate();
  const int n = model.state_dimension();
  if (settings.initial_state.size() != 0 && settings.initial_state.size() != n)
    violations.push_back({"initial_state", "has " + std::to_string(settings.initial_state.size()) +
                                               " entries, but model '" + model.name() + "' has " + std::to_string(n) +
                                               " states"});
  if (settings.symmetry == OrbitSymmetryChoice::symmetric && !model.symmetry_sign())
    violations.push_back({"symmetry", "model '" + model.name() + "' declares no symmetry"});
  if (violations.empty()) {
    // The transient's output times are the period ends, then the orbit's nodes on one period.
    const TimeGridCheck grid = check_time_grid(model.period(parameters), std::max(settings.transient_periods, 1),
                                               static_cast<double>(settings.ntst) * (settings.ncol + 1));
    if (!grid.ok()) violations.push_back({"transient_periods", grid.reason});
  }
  if (!violations.empty()) throw SettingsError(std::move(violations));

  const Eigen::VectorXd z0 = settings.initial_state.size() ? settings.initial_state : Eigen::VectorXd::Zero(n);
  IntegratorOptions transient = settings.integrator;
  transient.interrupt = settings.interrupt;
  NewtonOptions newton;
  newton.max_iterations = settings.newton_max_iterations;

  OrbitSolution out;
  auto attempt = [&](OrbitSymmetry symmetry) -> bool {
    const bool half = symmetry == OrbitSymmetry::half_period;
    auto system = std::make_shared<CollocationSystem>(model, CollocationMesh(settings.ntst, settings.ncol, half ? 0.5 : 1.0),
                                                      symmetry);
    Eigen::VectorXd u;
    try {
      u = orbit_from_initial_state(*system, parameters, z0, settings.transient_periods, transient);
      // A rotating gait: the same node values, the end node shifted by the winding.
      if (!half)
        if (const Eigen::VectorXi k = winding_over_period(model, parameters, u.head(n), transient); k.any())
          system = std::make_shared<CollocationSystem>(model, system->mesh(), symmetry, k);
    } catch (const StepBudgetExceeded& e) {
      out.status = OrbitStatus::step_budget_exceeded;
      out.message = e.what();
      return false;
    } catch (const IntegrationInterrupted& e) {
      out.status = OrbitStatus::interrupted;
      out.message = e.what();
      return false;
    }
    const NewtonReport report = solve_collocation(*system, parameters, u, newton);
    spdlog::debug("start: Newton on the {} formulation: {} in {} iterations (residual {:.3g})",
                  half ? "symmetric" : "full", report.converged ? "converged" : "failed", report.iterations,
                  report.residual_norm);
    if (!report.converged) {
      out.status = OrbitStatus::not_converged;
      out.message = "Newton on the collocation equations did not converge from the simulated start";
      return false;
    }
    out.status = OrbitStatus::converged;
    out.message.clear();
    out.orbit = Orbit{system, std::move(u), parameters};
    return true;
  };

  if (settings.symmetry == OrbitSymmetryChoice::symmetric) {
    attempt(OrbitSymmetry::half_period);
  } else if (attempt(OrbitSymmetry::none) && settings.symmetry == OrbitSymmetryChoice::automatic &&
             model.symmetry_sign() && asymmetry(*out.orbit.system, out.orbit.u) < 1e-6) {
    // automatic: a symmetric orbit is followed on half a period (docs/theory.md section 5).
    auto half = std::make_shared<CollocationSystem>(model, CollocationMesh(settings.ntst, settings.ncol, 0.5),
                                                    OrbitSymmetry::half_period);
    Eigen::VectorXd u = out.orbit.system->transfer(out.orbit.u, *half);
    if (solve_collocation(*half, parameters, u, newton).converged) out.orbit = Orbit{half, std::move(u), parameters};
  }
  if (out.converged()) {
    // The mesh's error control (docs/theory.md section 2), up to max_ntst (never below the mesh
    // asked for).
    const int limit = std::max(settings.ntst, settings.max_ntst);
    out.mesh_error =
        refine_to_mesh_tolerance(out.orbit.system, out.orbit.u, parameters, settings.mesh_tolerance, limit, newton);
  }
  return out;
}

OrbitMeasures measures_of(const Orbit& orbit) { return measure_orbit(*orbit.system, orbit.u, orbit.parameters); }

FloquetMultipliers multipliers_of(const Orbit& orbit) {
  return floquet_multipliers_of_map(orbit.system->period_map_jacobian(orbit.u, orbit.parameters),
                                    orbit.system->symmetry() == OrbitSymmetry::half_period);
}

}  // namespace swimcont

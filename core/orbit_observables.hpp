// Measures of a periodic orbit computed from its collocation polynomial (docs/theory.md section 9):
// state means, amplitudes and first-harmonic phases, period means of the model's observables,
// and, for planar swimmers (a model with a body-velocity observable), the locomotion
// measures of the paper's section 4: theta_bar, delta_theta, d, V_bar and kappa.
#pragma once

#include "core/collocation.hpp"

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace swimcont {

struct OrbitMeasures {
  // Flat, ordered name -> value list (CSV columns): period, [d, V_bar, theta_bar, delta_theta,
  // kappa], mean_<state>..., amplitude_<state>..., [phase_difference], mean_<observable>...
  std::vector<std::string> names;
  std::vector<double> values;
  Eigen::VectorXd mean_state;
  Eigen::VectorXd amplitude_state;
  bool has_locomotion = false;

  // Value by name; throws Error for an unknown name.
  double get(std::string_view name) const;
  bool has(std::string_view name) const;
};

// Names measure_orbit produces for a model (the branch table's columns), in order.
std::vector<std::string> orbit_measure_names(const Model& model);

// Range [lo, hi] of each state over one full period (half-period orbits extended by symmetry;
// a winding angle over the lap on its lift, docs/theory.md section 12): the extrema of the
// piecewise polynomial, located to rounding (docs/theory.md section 9).
void orbit_state_range(const CollocationSystem& system, const Eigen::VectorXd& u, Eigen::VectorXd& lo,
                       Eigen::VectorXd& hi);

// Measures over one full period starting at t = 0 (half-period orbits are extended by symmetry).
// The pose integrals use the Gauss collocation of theta' = T omega_b(s), x' = T Rot(theta) v(s)
// on the orbit's own mesh, so they share the orbit's order of accuracy.
// Without amplitudes (with_amplitudes = false) the measures cost one observable evaluation per
// collocation point; amplitudes locate the extrema of the piecewise polynomial exactly.
OrbitMeasures measure_orbit(const CollocationSystem& system, const Eigen::VectorXd& u, const Eigen::VectorXd& p,
                            bool with_amplitudes = true);

}  // namespace swimcont

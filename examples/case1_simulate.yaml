# Paper case 1 (section 3): Purcell's three-link swimmer, both joints active with equal springs,
#   tau_1 = A_1 sin(omega t) - k_1 phi_1,  tau_2 = A_2 cos(omega t) - k_2 phi_2
#   (the cos input is gamma_2 = pi/2),  A_1 = A_2 = 0.5, k_1 = k_2 = 1, omega = 1,
#   phi(0) = (2, 0), body frame at the middle link.
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json with the last period's d, V_bar, theta_bar, delta_theta, kappa,
#   mean_phi and amplitude_phi (per-period table in periods.csv, trajectory in trajectory.csv).
#   The paper: after a transient, symmetric oscillations about mean phi = 0 and straight-line
#   swimming (delta_theta = 0), with d < 0 (towards joint 2).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 1, k_2: 1, gamma_2: 1.5707963267948966}
simulate:
  initial_state: [2, 0]
  periods: 200
  until_converged: true
  tolerance: 1e-10
  samples_per_period: 100
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case1

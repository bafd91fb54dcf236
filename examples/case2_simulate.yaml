# Paper case 2 (section 3): three-link swimmer, joint 1 active, joint 2 passive, equal springs,
#   tau_1 = A_1 sin(omega t) - k_1 phi_1,  tau_2 = -k_2 phi_2,
#   A_1 = 0.5, A_2 = 0, k_1 = k_2 = 1, omega = 1, phi(0) = (2, 0), body frame at the middle link.
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json (last period: d, V_bar, theta_bar, delta_theta, kappa, mean_phi,
#   amplitude_phi). The paper: symmetric oscillations about mean phi = 0, straight swimming,
#   with |d| much smaller than in case 1.
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0, k_1: 1, k_2: 1}
simulate:
  initial_state: [2, 0]
  periods: 200
  tolerance: 1e-10
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case2

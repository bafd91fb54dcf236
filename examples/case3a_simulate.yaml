# Paper case 3 (section 3, main panel of its figure): three-link swimmer, joint 1 active with
#   no spring, joint 2 passive:  tau_1 = A_1 sin(omega t),  tau_2 = -k_2 phi_2,
#   A_1 = 0.5, A_2 = 0, k_1 = 0, k_2 = 1, omega = 1, phi(0) = (-1.88, 0.0189).
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json (last period). The paper: the symmetric orbit about phi = 0 is unstable;
#   the oscillations drift and converge to mean (phi_1, phi_2) = (pi, 0), links 1 and 2 folded,
#   still swimming straight (delta_theta = 0).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0, k_1: 0, k_2: 1}
simulate:
  initial_state: [-1.88, 0.0189]
  periods: 2000
  tolerance: 1e-10
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case3a

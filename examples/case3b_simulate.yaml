# Paper case 3 (section 3, inset of its figure): as case3a_simulate.yaml, tau_1 = A_1 sin(omega t),
#   tau_2 = -k_2 phi_2, A_1 = 0.5, A_2 = 0, k_1 = 0, k_2 = 1, omega = 1, but from
#   phi(0) = (-2.5, -2).
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json (last period). The paper: convergence to the mirror solution, mean
#   (phi_1, phi_2) = (-pi, 0) (the same gait as (pi, 0): with k_1 = 0, phi_1 -> phi_1 + 2 pi
#   is a symmetry).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0, k_1: 0, k_2: 1}
simulate:
  initial_state: [-2.5, -2]
  periods: 2000
  tolerance: 1e-10
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case3b

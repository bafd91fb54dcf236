# Paper case 7 (six-link swimmer section): six links, body frame at the head link, all five
#   joints forced with a constant phase lag,
#   tau_i = A_i sin(omega t - (i-1) psi) - k_i phi_i,  A_i = 1, k_i = 1, psi = pi/5, omega = 1,
#   phi_i(0) = 0.
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json (last period). The paper: symmetric oscillations about mean phi = 0,
#   straight swimming, the amplitude smallest at joint 3 and growing towards both ends.
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, psi: 0.6283185307179586,
               A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
simulate:
  initial_state: [0, 0, 0, 0, 0]
  periods: 500
  tolerance: 1e-10
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case7

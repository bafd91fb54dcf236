# Paper case 8 (six-link swimmer section): six links, body frame at the head link, only the
#   first joint forced,  tau_i = A_i sin(omega t) - k_i phi_i,  A_1 = 1, A_2..A_5 = 0, k_i = 1,
#   omega = 1, phi_i(0) = 0.
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-10.
# Prints: summary.json (last period). The paper: symmetric oscillations about mean phi = 0,
#   straight swimming, the amplitudes decreasing from head to tail.
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, A_1: 1, A_2: 0, A_3: 0, A_4: 0, A_5: 0,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
simulate:
  initial_state: [0, 0, 0, 0, 0]
  periods: 500
  tolerance: 1e-10
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/case8

# Paper case 9 (section 5, Fig. 14): six links, only the head joint active with a soft spring,
#   tau_1 = sin(omega t) - 0.01 phi_1, tau_i = -phi_i (i = 2..5), omega = 0.5, phi(0) = (1, 0, 0, 0, 0),
#   body frame at the head.
# Method: `swimcont simulate`: adaptive Dormand-Prince 5(4) with dense output (relative
#   tolerance 1e-10, absolute 1e-12), period by period until max |phi(kT) - phi((k-1)T)| < 1e-9.
# Prints: summary.json of the last period. The paper: at omega = 0.5 a symmetric orbit (mean phi = 0,
#   delta_theta = 0: straight swimming).
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 0.5, A_1: 1, A_2: 0, A_3: 0, A_4: 0, A_5: 0, k_1: 0.01, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
simulate:
  initial_state: [1, 0, 0, 0, 0]
  periods: 3000
  tolerance: 1e-9
  samples_per_period: 50
output: out/case9a

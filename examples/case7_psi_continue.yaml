# Paper case 7 / Fig. 11(c): six links, every joint active with phase lag psi,
#   tau_i = sin(omega t - (i-1) psi) - phi_i, omega = 1, psi in [0, pi]; body frame at the head.
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: the maximum of d near psi = 0.385 pi and the zero of d near psi = 0.9055 pi (paper).
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, psi: 0.6283185307179586, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
continue:
  parameter: psi
  range: [0, 3.141592653589793]
  start: {transient_periods: 30}
  step: {initial: 0.02, max: 0.1}
  mesh: {ntst: 30}
output: out/case7_psi_continue

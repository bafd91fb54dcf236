# Paper case 9 / Figs. 14-15: six links, only the head joint active with a soft spring,
#   A_1 = 1, k_1 = 0.01, k_2..k_5 = 1, omega from 0.5 to 1, from phi(0) = (1, 0, 0, 0, 0).
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: the symmetry-breaking pitchfork between omega = 0.5 (symmetric, Fig. 14) and
#   omega = 1 (asymmetric, Fig. 15); swimcont finds it subcritical, with folds of the
#   asymmetric branches just below it (a narrow range of bistability).
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 0.5, A_1: 1, A_2: 0, A_3: 0, A_4: 0, A_5: 0, k_1: 0.01, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
continue:
  parameter: omega
  range: [0.5, 1]
  direction: up
  start: {initial_state: [1, 0, 0, 0, 0], transient_periods: 100}
  user_points: [1]
  mesh: {ntst: 60}
output: out/case9_continue

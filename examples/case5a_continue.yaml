# Paper case 5 / Fig. 12 (blue): both joints active, large stiffness ratio,
#   A_1 = A_2 = 0.5 (cos input on joint 2: gamma_2 = pi/2), k_1 = 0.1, k_2 = 1, omega in [0.02, 100].
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: d changes sign twice (direction reversals), with a maximum of |d| between them.
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 0.1, k_2: 1, gamma_2: 1.5707963267948966}
continue:
  parameter: omega
  range: [0.02, 100]
  scale: log
  start: {symmetric: "true", transient_periods: 10}
  mesh: {ntst: 60}
output: out/case5a_continue

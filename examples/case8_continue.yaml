# Paper case 8 / Fig. 13(b,c): six links, only the head joint active, A_1 = 1, k_i = 1,
#   omega in [0.05, 50].
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: two different optimal frequencies, a maximum of |d| and a maximum of |V_bar|.
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, A_1: 1, A_2: 0, A_3: 0, A_4: 0, A_5: 0, k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
continue:
  parameter: omega
  range: [0.05, 50]
  scale: log
  start: {transient_periods: 30}
  mesh: {ntst: 30}
output: out/case8_continue

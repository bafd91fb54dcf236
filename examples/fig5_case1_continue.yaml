# Paper Fig. 5, case 1: both joints active with equal springs (the cos input is gamma_2 = pi/2),
#   A_1 = A_2 = 0.5, k_1 = k_2 = 1, omega in [0.01, 100] (log scale).
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: one stable symmetric branch, no bifurcation, |d| monotone in omega (no extremum
#   of d) and one interior maximum of |V_bar|.
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 1, k_2: 1, gamma_2: 1.5707963267948966}
continue:
  parameter: omega
  range: [0.01, 100]
  scale: log
  mesh: {ntst: 40}
output: out/fig5_case1_continue

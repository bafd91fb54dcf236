# Paper case 6 / Fig. 7: as case 4 with an even softer active joint and weaker input,
#   A_1 = 0.3, k_1 = 0.001, k_2 = 1, omega in [0.2, 55] (the paper: (0, 55]; below 0.2 phi_1
#   swings over hundreds of radians, A_1 / k_1 = 300, and needs a much finer mesh).
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: a pitchfork pair on the symmetric branch, and zeros of delta_theta (of the net
#   curvature kappa = delta_theta / d: steering reversal) on the asymmetric branches.
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 5, A_1: 0.3, A_2: 0, k_1: 0.001, k_2: 1}
continue:
  parameter: omega
  range: [0.2, 55]
  scale: log
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 60}
output: out/case6_continue

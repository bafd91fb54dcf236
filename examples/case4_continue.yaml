# Paper case 4 / Fig. 6: three links, one active joint with a soft spring,
#   tau_1 = A_1 sin(omega t) - k_1 phi_1, tau_2 = -k_2 phi_2, A_1 = 0.5, k_1 = 0.01, k_2 = 1,
#   omega in [0.085, 10] (log scale); every branch is sampled at omega = 2 (a user point).
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: the symmetric branch with its two supercritical pitchforks (paper: 1.16 < omega < 8.77),
#   the two mirror-image asymmetric branches joining them, and at omega = 2 the asymmetric
#   orbits' initial states (paper: (0.166, 0.0702) and (-1.975, 0.028)).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
continue:
  parameter: omega
  range: [0.085, 10]
  scale: log
  user_points: [2]
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
output: out/case4_continue

# Paper Fig. 8 (eq. case 7 of section 4): the active joint's stiffness k_1 in [0, 0.025] at
#   omega = 5, A_1 = 0.5, A_2 = 0, k_2 = 1, followed down from k_1 = 0.025.
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: one supercritical pitchfork in k_1; the asymmetric branches end at k_1 = 0 with
#   mean phi_1 = +-pi (the folded configuration of case 3).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 5, A_1: 0.5, A_2: 0, k_1: 0.025, k_2: 1}
continue:
  parameter: k_1
  range: [0, 0.025]
  direction: down
  start: {symmetric: "true", transient_periods: 20}
  step: {initial: 0.001, max: 0.05}
  mesh: {ntst: 50}
output: out/fig8_continue

# Paper case 7 / Fig. 11(a,b) at a second phase lag: six links, psi = pi/2, omega in [0.05, 50].
# Method: `swimcont continue`: pseudo-arclength continuation of the orthogonal-collocation
#   problem (NCOL 4 Gauss points, NTST grown by the error estimate), Newton with the structured
#   condensation solver, Floquet multipliers from the same condensation;
#   symmetric orbits on half a period (docs/theory.md section 5), branch switching at pitchforks.
#   Special points located to 1e-8 in the parameter.
# Prints: as for psi = pi/5: no extremum of d, one optimal omega for V_bar.
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, psi: 1.5707963267948966, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
continue:
  parameter: omega
  range: [0.05, 50]
  scale: log
  start: {transient_periods: 30}
  mesh: {ntst: 30}
output: out/case7_omega_psi_half_pi_continue

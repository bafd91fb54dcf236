# Paper case 7 / Fig. 11: six links, every joint active with phase lag psi,
#   tau_i = sin(omega t - (i-1) psi) - phi_i; the paper scans omega for several psi and finds
#   an optimal frequency for the mean speed at each psi.
# Method: `swimcont optimise`: Ipopt on the reduced problem, the variables (omega, psi) alone,
#   the periodic orbit re-solved by collocation Newton at each trial point (symmetric orbit on
#   half a period, NCOL 4, NTST grown by the error estimate), the gradient from the orbit's
#   sensitivities; limited-memory quasi-Newton Hessian; tolerance 1e-8.
# Prints: the fastest gait over both, an interior maximum of |V_bar| at omega = 10.543,
#   psi = 2.0114 (0.640 pi), twice the mean speed of the start (omega = 1, psi = 1.2); stable.
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, psi: 1.2, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
optimise:
  objective: V_bar
  absolute: true
  variables: {omega: [0.2, 40], psi: [0, 3.141592653589793]}
  start: {transient_periods: 30}
  mesh: {ntst: 30}
output: out/case7_optimise

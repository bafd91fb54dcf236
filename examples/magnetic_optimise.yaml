# The magnetic swimmer (docs/model.md, "The magnetic swimmer"): the field frequency omega that
#   makes it fastest, N = 3, m_B0 = b = k_i = 1.
# Method: `swimcont optimise`: Ipopt on the reduced problem in omega alone, the periodic orbit
#   re-solved by collocation Newton at each trial point (symmetric orbit on half a period, NCOL 4,
#   NTST 40 grown by the error estimate), the gradient from the orbit's sensitivities.
# Prints: summary.json with the optimal omega, |V_bar| there and its stability.
model:
  plugin: magnetic
  options: {links: 3}
  parameters: {omega: 1, m_B0: 1, b: 1, k_1: 1, k_2: 1}
optimise:
  objective: V_bar
  absolute: true
  variables: {omega: [0.1, 10]}
  start: {symmetric: "true", transient_periods: 30}
  mesh: {ntst: 40}
output: out/magnetic_optimise

# The magnetic swimmer (docs/model.md, "The magnetic swimmer") continued in the field frequency
# omega from the symmetric orbit of examples/magnetic_simulate.yaml (omega = 1), for
# omega in [0.5, 2], with a user point at omega = 1.5.
# Method: `swimcont continue`, symmetric (half-period) formulation, NTST 40, NCOL 4.
# Prints: summary.json with the user point's d, V_bar, delta_theta, the means (0 on the symmetric
#   branch) and its initial state; branches.csv has theta_bar at every point, the period mean of
#   theta_1 (the orientation state), which agrees with `simulate` at the same omega (d = 0.0516992,
#   theta_bar = 1.3e-10 from simulate at omega = 1.5).
model:
  plugin: magnetic
  options: {links: 3}
  parameters: {omega: 1, m_B0: 1, b: 1, k_1: 1, k_2: 1}
continue:
  parameter: omega
  range: [0.5, 2]
  user_points: [1.5]
  start: {symmetric: "true", transient_periods: 30}
  mesh: {ntst: 40, ncol: 4}
output: out/magnetic_omega_continue

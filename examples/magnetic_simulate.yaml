# The magnetic swimmer (docs/model.md, "The magnetic swimmer"): three links of length 1 with
# passive joint springs k_1 = k_2 = 1 and a magnetised head in a field of direction
# b sin(omega t), b = 1, omega = 1; head torque m_B0 sin(b sin(omega t) - theta_1), m_B0 = 1.
# The head's absolute angle theta_1 is a state, declared as the orientation state (the pose
# angle starts from it, so theta_bar is the period mean of theta_1) and as an angle state.
# Method: `swimcont simulate` from the straight swimmer at rest along the field's mean direction,
#   period by period until max |z(kT) - z((k-1)T)| < 1e-10.
# Prints: summary.json with the last period's d, V_bar, theta_bar, delta_theta, the means and
#   amplitudes of theta_1, phi_1, phi_2. The field swings symmetrically about theta = 0: the
#   orbit is symmetric (means 0), the swimmer goes straight (delta_theta = 0) with theta_bar = 0.
model:
  plugin: magnetic
  options: {links: 3}
  parameters: {omega: 1, m_B0: 1, b: 1, k_1: 1, k_2: 1}
simulate:
  initial_state: [0, 0, 0]
  periods: 400
  until_converged: true
  tolerance: 1e-10
  samples_per_period: 100
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12}
output: out/magnetic_simulate

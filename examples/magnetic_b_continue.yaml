# The magnetic swimmer (docs/model.md, "The magnetic swimmer") continued in the field's swing b
# from the symmetric orbit at b = 1 (N = 3, omega = m_B0 = k_i = 1), b in [0.5, 4].
# Method: `swimcont continue`, symmetric (half-period) formulation, NTST 40, NCOL 4; switching at
#   the pitchfork of the symmetric branch onto the full-period branches born there.
# Prints: the symmetric branch's pitchfork at b = 2.758 (subcritical: the asymmetric orbits born
#   there are unstable). The two asymmetric branches turn the head round: theta_1's mean grows by
#   2 pi along them (through a fold at b = 2.112, where the head points against the field's mean
#   direction), and each comes back to the pitchfork's orbit shifted by +2 pi or -2 pi. theta_1
#   is an angle state, so that is the start orbit again: each ends with stop reason
#   closes_modulo_2pi (docs/theory.md section 12) instead of winding on for ever.
model:
  plugin: magnetic
  options: {links: 3}
  parameters: {omega: 1, m_B0: 1, b: 1, k_1: 1, k_2: 1}
continue:
  parameter: b
  range: [0.5, 4]
  start: {symmetric: "true", transient_periods: 30}
  mesh: {ntst: 40, ncol: 4}
output: out/magnetic_b_continue

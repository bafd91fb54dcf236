# Paper case 2 (Fig. 5): one active joint (A_1 = 0.5) and one passive joint (A_2 = 0), k_1 = 1.
#   The fastest gait when the mean input power may not exceed 0.01, over the forcing frequency
#   and the stiffness of the passive joint.
# Method: `swimcont optimise`: Ipopt on the reduced problem (omega, k_2), the periodic orbit
#   re-solved by collocation Newton at each trial point (symmetric orbit on half a period,
#   NCOL 4, NTST 40 grown by the error estimate), gradients of V_bar and of the power from the
#   orbit's sensitivities; limited-memory quasi-Newton Hessian; tolerance 1e-8.
# Prints: the power cap active at the optimum (mean_input_power = 0.01), a softer passive joint
#   than the start's (k_2 = 0.132) at omega = 0.765; stable.
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 3, A_1: 0.5, A_2: 0, k_1: 1, k_2: 1}
optimise:
  objective: V_bar
  absolute: true
  variables: {omega: [0.2, 30], k_2: [0.05, 20]}
  at_most: {mean_input_power: 0.01}
  mesh: {ntst: 40}
output: out/case2_optimise

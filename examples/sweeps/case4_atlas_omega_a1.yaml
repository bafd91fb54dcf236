# An atlas of case 4 (the paper's three-link swimmer, section 5.3) in (omega, A_1): one symmetric
# periodic orbit per cell of a grid of the driven joint's amplitude A_1 (k_1 = 0.01, as in
# examples/case4_continue.yaml) and the frequency omega (log), its mean speed V_bar, net
# displacement per period d and largest Floquet multiplier (the stability region: below 1).
# Cells along omega warm-start from their neighbour's orbit (sweep.warm_start).
# docs/paper-reproduction.md, "Atlases with swimcont sweep".
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
sweep:
  job: orbit
  linear: {A_1: [0.1, 1.5, 8]}
  log: {omega: [0.1, 10, 21]}
  warm_start: true
orbit:
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
output: case4_atlas_omega_a1

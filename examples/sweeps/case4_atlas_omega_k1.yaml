# An atlas of case 4 (the paper's three-link swimmer, section 5.3) in (omega, k_1): in each cell
# of a log grid of the first spring k_1 the continuation in omega over the paper's range, with its
# symmetric pitchforks, where the symmetric gait loses stability (the boundary of Fig. 9).
# docs/paper-reproduction.md, "Atlases with swimcont sweep".
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
sweep:
  job: continue
  log: {k_1: [1e-3, 0.1, 13]}
continue:
  parameter: omega
  range: [0.085, 10]
  scale: log
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
output: case4_atlas_omega_k1

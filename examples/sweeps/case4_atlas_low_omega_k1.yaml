# The low-omega region of case 4's (omega, k_1) atlas: omega in [0.05, 0.5], k_1 from 1e-2 down
# to 1e-5, where the symmetric gait is not simply stable. One symmetric orbit per cell with its
# largest Floquet multiplier (above 1: unstable) and mean speed. k_1 is the fastest parameter and
# runs downwards: each cell warm-starts from the orbit at the next larger k_1 (a cold start from
# rest fails below k_1 = 1e-3 at omega < 0.2: the passive link's slow relaxation). The boundaries
# of the unstable regions are traced by `follow` (examples/sweeps/case4_low_omega_follow.yaml).
# docs/paper-reproduction.md, "Atlases with swimcont sweep".
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 0.2, A_1: 0.5, A_2: 0, k_1: 0.001, k_2: 1}
sweep:
  job: orbit
  log: {omega: [0.05, 0.5, 21]}
  # quarter decades, downwards (relative steps <= 0.44, below warm_start_max_step)
  values: {k_1: [1e-2, 5.6e-3, 3.2e-3, 1.8e-3, 1e-3, 5.6e-4, 3.2e-4, 1.8e-4, 1e-4, 5.6e-5, 3.2e-5, 1.8e-5, 1e-5]}
  warm_start: true
orbit:
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
output: case4_atlas_low_omega_k1

# The boundaries of the unstable regions of case 4 at low omega (the atlas
# examples/sweeps/case4_atlas_low_omega_k1.yaml): the symmetric branch at k_1 = 1e-4 in omega over
# [0.05, 0.5] locates the symmetry-breaking pitchforks that bound each unstable band, and `follow`
# traces each pitchfork curve in (omega, k_1) down to k_1 = 1e-5 and up until it leaves the
# range or closes (theory.md section 10). docs/paper-reproduction.md, "Atlases with swimcont sweep".
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 0.3, A_1: 0.5, A_2: 0, k_1: 0.0001, k_2: 1}
continue:
  parameter: omega
  range: [0.05, 0.5]
  scale: log
  switch: none
  start: {symmetric: "true", transient_periods: 400}
  mesh: {ntst: 50, ncol: 4}
  follow: {parameter: k_1, range: [1e-5, 1e-2], scale: log}
output: case4_low_omega_follow

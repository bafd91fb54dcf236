# An atlas of case 7 (the paper's six-link swimmer, every joint active, Fig. 11) in (omega, psi):
# one periodic orbit per cell of a grid of the phase lag psi and the frequency omega (log), its
# mean speed V_bar and net displacement per period d (d = 0: the swimming direction reverses) and,
# per psi, the omega of the fastest gait (the optimum ridge). Cells along omega warm-start from
# their neighbour's orbit. docs/paper-reproduction.md, "Atlases with swimcont sweep".
model:
  plugin: nlink
  options: {links: 6, body_link: 1}
  parameters: {omega: 1, psi: 0.6283185307179586, A_1: 1, A_2: 1, A_3: 1, A_4: 1, A_5: 1,
               k_1: 1, k_2: 1, k_3: 1, k_4: 1, k_5: 1}
sweep:
  job: orbit
  # 0.05 pi to 0.95 pi (at psi = 0 and pi the wave is symmetric: d = 0 identically)
  linear: {psi: [0.15707963267948966, 2.9845130209103035, 19]}
  log: {omega: [0.2, 40, 16]}
  warm_start: true
orbit:
  start: {transient_periods: 30}
  mesh: {ntst: 30, ncol: 4}
output: case7_atlas_omega_psi

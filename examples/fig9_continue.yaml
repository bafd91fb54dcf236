# Paper Fig. 9: the stability limit of the symmetric orbit in the k_1-omega plane
#   (A_1 = 0.5, A_2 = 0, k_2 = 1): the curve of symmetry-breaking pitchforks.
# Method: `swimcont continue`: the symmetric branch of case 4 (k_1 = 0.01) in omega locates its
#   two pitchforks; `follow` then traces the pitchfork curve through them in (omega, k_1), by
#   pseudo-arclength in (log omega, k_1) with det(I + DP) = 0 solved along each corrector line
#   (theory.md section 10). The paper drew the curve through brute-force points with a 6th-order
#   polynomial fit.
# Prints: the curve from k_1 = 0.0005 up to its tip and back down, written to
#   pitchfork_curves.csv; the symmetric orbit is unstable below it (the paper: stable above).
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
continue:
  parameter: omega
  range: [0.2, 100]
  scale: log
  switch: none
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
  detect: {zeros: "", extrema: ""}
  follow: {parameter: k_1, range: [0.0005, 0.03]}
output: out/fig9_continue

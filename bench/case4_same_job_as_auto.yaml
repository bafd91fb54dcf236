# The case-4 diagram as AUTO-07p computes it, for docs/benchmarks.md: examples/case4_continue.yaml
# (the symmetric branch over [0.085, 10] with Floquet multipliers, both pitchforks located, the
# two asymmetric branches, the user point omega = 2) without the zeros and extrema of the orbit
# measures, which AUTO-07p does not locate.
#   /usr/bin/time -f "%U s" build/apps/swimcont continue bench/case4_same_job_as_auto.yaml --output /tmp/x --force --quiet
model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
continue:
  parameter: omega
  range: [0.085, 10]
  scale: log
  user_points: [2]
  start: {symmetric: "true", transient_periods: 5}
  mesh: {ntst: 50, ncol: 4}
  detect: {zeros: "", extrema: ""}  # AUTO-07p's job: no observable zeros or extrema
output: out/case4_same_job_as_auto

# A long chain in omega (docs/benchmarks.md, "Long chains"): the case-8 set-up with 24 links,
# only the head joint active, A_1 = 1, every k_i = 1 (the defaults), omega from 1 down to 0.3 and up to 5.
# A benchmark config, not an example: no expected file; run with
#   /usr/bin/time -f "%U s user" build/apps/swimcont continue bench/nlink24_continue.yaml --output /tmp/n24 --force --quiet
model:
  plugin: nlink
  options: {links: 24, body_link: 1}
  parameters: {omega: 1, A_1: 1}
continue:
  parameter: omega
  range: [0.3, 5]
  scale: log
  start: {transient_periods: 30}
  mesh: {ntst: 30}
output: out/nlink24_continue

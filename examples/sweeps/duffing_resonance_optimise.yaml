# The resonance of the forced Duffing oscillator per forcing amplitude: in each cell the forcing
# frequency of the largest amplitude (`optimise`), which a hardening spring moves up with A
# (docs/user-guide.md, "swimcont sweep").
model:
  plugin: duffing
  parameters: {omega: 1.0, c: 0.2, k: 1.0, b: 0.1, A: 0.5}
sweep:
  job: optimise
  values: {A: [0.25, 0.5]}
optimise:
  objective: amplitude_x
  goal: maximise
  variables: {omega: [0.6, 1.6]}
  start: {transient_periods: 30}
  mesh: {ntst: 30}
output: duffing_resonance_optimise

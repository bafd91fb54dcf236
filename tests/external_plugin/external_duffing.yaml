# The out-of-tree plugin of tests/external_plugin: forced Duffing oscillator
#   x'' + c x' + k x + b x^3 = A cos(omega t), c = 0.2, k = 1, b = 0.1, A = 0.5, omega = 1.2,
#   from (x, v) = (0.1, 0).
# Method: `swimcont simulate`, Dormand-Prince 5(4) (relative tolerance 1e-10, absolute 1e-12),
#   until max |z(kT) - z((k-1)T)| < 1e-10.
# Prints: summary.json; the odd nonlinearity gives a symmetric periodic orbit, mean (x, v) = 0.
model:
  plugin: external_duffing
  parameters: {omega: 1.2, c: 0.2, k: 1, b: 0.1, A: 0.5}
simulate:
  initial_state: [0.1, 0]
  periods: 1000
  tolerance: 1e-10
output: out/external_duffing

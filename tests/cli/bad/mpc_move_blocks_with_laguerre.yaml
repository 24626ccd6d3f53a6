# expect: controller.control_horizon: is not used with Laguerre moves
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: mpc
  control_horizon: [1, 2, 4]
  laguerre_pole: 0.5
  terms: 3

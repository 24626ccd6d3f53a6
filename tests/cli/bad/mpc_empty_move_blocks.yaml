# expect: controller.control_horizon: must be a number Nc or a non-empty list of block lengths
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: mpc
  prediction_horizon: 10
  control_horizon: []

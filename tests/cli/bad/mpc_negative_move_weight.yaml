# expect: controller.move_weight: move weights must be >= 0
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: mpc
  move_weight: -1e-3

# expect: controller.model: the rhlq controller does not support model dead time (use type: dmc)
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: rhlq
  horizon: 1
  model:
    transfer_function: {numerator: [1], denominator: [1, 3], dead_time: 0.02}

# expect: controller.model: has 2 state(s) but the plant has 1: the mpc controller feeds back the plant's states
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: mpc
  model:
    transfer_function: {numerator: [1], denominator: [1, 4, 3]}

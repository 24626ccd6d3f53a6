# expect: controller.model: controller.model needs exactly one of 'transfer_function' or 'state_space' (got both)
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: dmc
  model_horizon: 20
  model:
    transfer_function: {numerator: [1], denominator: [1, 3]}
    state_space: {A: [[-3]], B: [[1]], C: [[1]], D: [[0]]}

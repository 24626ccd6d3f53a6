# expect: controller.model.transfer_functon: unknown key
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
    transfer_functon: {numerator: [1], denominator: [1, 3]}

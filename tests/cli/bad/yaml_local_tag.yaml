# expect: plant.outputs[0].unit: a YAML tag (!/s) is not supported: remove it, or quote a value that starts with '!'
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: !/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: dmc
  model_horizon: 20

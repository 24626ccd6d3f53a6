# expect: disturbances[0]: needs exactly one of 'output', 'input' or 'state' (where the disturbance enters)
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
disturbances:
  - {name: d, unit: rad, signal: 1}
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: dmc
  model_horizon: 20

# expect: controller.constraints.delta_a.move_max: unknown key; expected one of: min max rate_min rate_max
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: laguerre
  pole: 2
  terms: 3
  horizon: 1
  constraints:
    delta_a: {move_max: 1}

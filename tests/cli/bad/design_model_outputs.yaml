# expect: controller.model: must have the plant's 1 input(s) and 1 output(s) (got 1 and 2)
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: laguerre
  pole: 5
  terms: 2
  horizon: 0.5
  model:
    state_space: {A: [[-3]], B: [[1]], C: [[1], [2]], D: [[0], [0]]}

# expect: plant.transfer_function.dead_time: elements (1,1) and (2,1) have dead times 1 s and 7 s: the non-zero elements of one input column must share their dead time
# The Wood-Berry column's delays do not factor into input delays (they would need internal delays).
plant:
  transfer_function:
    numerator: [[[12.8], [-18.9]], [[6.6], [-19.4]]]
    denominator: [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]]
    dead_time: [[1, 3], [7, 3]]
  inputs: [{name: reflux, unit: lb/min}, {name: steam, unit: lb/min}]
  outputs: [{name: xd, unit: mol%}, {name: xb, unit: mol%}]
references:
  xd: {type: step, time: 0, value: 1}
simulation: {duration: 10, sample_time: 1}
controller:
  type: dmc
  model_horizon: 60
  prediction_horizon: 20
  control_horizon: 3
  output_weight: 1
  move_weight: 1

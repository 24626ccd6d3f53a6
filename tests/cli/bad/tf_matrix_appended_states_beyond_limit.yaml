# expect: plant.transfer_function.denominator: the elements have 404 states in all before the minimal realisation; at most 400
plant:
  transfer_function:
    numerator: [[[12.8], [-18.9]], [[6.6], [-19.4]]]
    denominator: [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]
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

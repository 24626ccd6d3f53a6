# expect: disturbances[0].input: input reflux reaches the outputs through several dead times
# Wood-Berry: reflux reaches xd after 1 min and xb after 7; a disturbance added to reflux through the
# plant's B column would reach both at once, so it is refused.
plant:
  transfer_function:
    numerator: [[[12.8], [-18.9]], [[6.6], [-19.4]]]
    denominator: [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]]
    dead_time: [[1, 3], [7, 3]]
  inputs: [{name: reflux, unit: lb/min}, {name: steam, unit: lb/min}]
  outputs: [{name: xd, unit: mol%}, {name: xb, unit: mol%}]
disturbances:
  - {name: leak, unit: lb/min, input: reflux, signal: {type: step, time: 5, value: 0.1}}
references:
  xd: {type: step, time: 0, value: 1}
simulation: {duration: 10, sample_time: 1}
controller:
  type: dmc
  model_horizon: 60
  prediction_horizon: 20
  control_horizon: 3

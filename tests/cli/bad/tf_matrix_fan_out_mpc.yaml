# expect: plant: the discrete state-space MPC (type: mpc) does not support plant dead time
# The Wood-Berry column's dead times differ within an input column: the plant fans the inputs out into
# delayed channels, which only the step-response DMC designs on; a state-space MPC is refused.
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
  type: mpc
  prediction_horizon: 20
  control_horizon: 3

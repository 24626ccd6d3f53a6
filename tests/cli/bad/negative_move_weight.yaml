# expect: controller.move_weight: move weights must be >= 0
plant:
  transfer_function:
    numerator: [1.1965]
    denominator: [0.0502, 1]
  inputs:
    - {name: delta_a, unit: deg}
  outputs:
    - {name: p, unit: deg/s}
references:
  p: {type: step, time: 0, value: 5}
simulation:
  duration: 6
  sample_time: 0.1
controller:
  type: dmc
  model_horizon: 60
  prediction_horizon: 50
  control_horizon: 5
  output_weight: 1
  move_weight: -0.1

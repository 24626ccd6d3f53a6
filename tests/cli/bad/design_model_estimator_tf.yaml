# expect: controller.model: the estimator is designed on it and estimates the plant's 2 named state(s): it must be a state_space model with 2 states
plant:
  state_space: {A: [[-1, 0], [1, 0]], B: [[1], [0]], C: [[0, 1]], D: [[0]]}
  states: [{name: p, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: phi, unit: rad}]
references:
  phi: 0.1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: lqr
  model:
    transfer_function: {numerator: [1], denominator: [1, 1, 0]}
estimator: {type: kalman, process_noise: 0.01, measurement_noise: 0.001}

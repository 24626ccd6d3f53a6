# expect: controller.exponential_weighting: 'plain' applies to alpha alone: with beta > 0
name: laguerre_roll_angle
description: Laguerre MPC of the roll angle, eq. 49, 1 rad step
plant:
  state_space:
    A: [[-19.9149, 0], [1, 0]]
    B: [[-23.8289], [0]]
    C: [[0, 1]]
  states: [{name: p, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: phi, unit: rad}]
references:
  phi: {type: step, time: 0, value: 1}
simulation: {duration: 3, sample_time: 0.01}
controller:
  type: laguerre
  pole: 3
  terms: 4
  horizon: 3
  output_weight: 1
  rate_weight: 0.01
  alpha: 1
  beta: 0.5
  exponential_weighting: plain
  state: measured

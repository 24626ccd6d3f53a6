# Disturbances into an input and a state (docs/robustness.md): the LQR bank autopilot of
# trainer60_bank_lqr.yaml on the Trainer-60 lateral model (eq. 48) with a misrigged aileron, a
# 1 deg (0.01745 rad) bias added to the applied aileron from t = 0, and a rolling-moment gust,
# dp/dt += 3 rad/s^2 from t = 2 s to 3 s (about 7 deg of aileron's worth of roll acceleration),
# both unmeasured. The integral action on phi and v removes the bias's offset (the commanded
# aileron settles 1 deg lower than in trainer60_bank_lqr) and returns the bank to 30 deg after
# the gust; the roll-out at t = 5 s is the nominal one.
name: trainer60_bank_lqr_disturbed
description: trainer60_bank_lqr with a misrigged aileron (1 deg bias) and a rolling-moment gust into p
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: v, unit: m/s}]
disturbances:
  - {name: aileron_bias, unit: rad, input: delta_a, signal: {type: step, time: 0, value: 0.01745}}
  - {name: rolling_moment, unit: rad/s^2, state: p, signal: {type: sequence, times: [2, 3], values: [3, 0]}}
references:
  phi: {type: sequence, times: [0, 5], values: [0.5236, 0]}
simulation: {duration: 10, sample_time: 0.01}
controller:
  type: lqr
  design: discrete
  tracked_outputs: [phi, v]
  output_weight: {phi: 10, p: 0, r: 0, v: 1}
  integral_weight: {phi: 30, v: 30}
  input_weight: {delta_a: 1, delta_r: 1}
  constraints:
    delta_a: {min: -0.436, max: 0.436}
    delta_r: {min: -0.436, max: 0.436}
analysis:
  flying_qualities:
    category: B
    states: {v: v, p: p, r: r, phi: phi}

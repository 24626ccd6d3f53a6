# A two-input, two-output transfer-function matrix under the legacy step-response DMC: the roll and
# yaw rates p, r [rad/s] of the Trainer-60 from aileron and rudder [rad], written as the legacy
# toolbox's multi-input step format would take them (MATLAB: tf({num11, num12; num21, num22}, den)).
# The elements are the rate subsystem of the paper's eq. 48 (states v, p, r; the slow phi -> v
# gravity term left out, as for a rate-loop design), each over the common third-order denominator
# det(sI - A3), to 10 significant digits; uavmpc realises the matrix minimally (3 states, the Dutch
# roll at 6.1 Hz and the roll mode at 17.4 rad/s). The rudder path carries a 0.02 s servo delay:
# the dead times of one input column are that input's delay. Roll-rate step of 0.5 rad/s (29 deg/s)
# at t = 0.1 s while the yaw rate is held at zero, aileron and rudder within +-25 deg.
name: trainer60_rates_tf_dmc
description: 2x2 transfer-function matrix (eq. 48 rates), DMC, rudder delay 0.02 s
plant:
  transfer_function:
    numerator:
      - [[-23.8289, -171.4432599, -30934.12649], [1.5015, -109.1570697, 3660.418942]]
      - [[-11.7532, 325.6276568, 258.526782], [-15.2855, -195.94235, 2742.414769]]
    denominator: [1, 23.2839, 1565.460212, 25424.44407]
    dead_time: [[0, 0.02], [0, 0.02]]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: p, unit: rad/s}, {name: r, unit: rad/s}]
references:
  p: {type: step, time: 0.1, value: 0.5}
  r: {type: constant, value: 0}
simulation: {duration: 2.5, sample_time: 0.01}
controller:
  type: dmc
  model_horizon: 300
  prediction_horizon: 40
  control_horizon: 4
  output_weight: {p: 1, r: 1}
  move_weight: {delta_a: 0.01, delta_r: 0.01}
  constraints:
    delta_a: {min: -0.436, max: 0.436}
    delta_r: {min: -0.436, max: 0.436}

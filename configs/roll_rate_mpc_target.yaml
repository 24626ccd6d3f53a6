# The two-layer structure (the paper's Fig. 1) with the discrete state-space MPC (Wang) as the
# dynamic layer: paper_fig4_target's task (p <= 4.8 deg/s below the 5 deg/s set-point, |delta_a|
# <= 4.3 deg, D = -10 through Y_d at t = 3 s) with `type: mpc`. The target layer gives 4.8 deg/s,
# then the aileron limit's steady state 1.1965*4.3 - 1 = 4.14495 deg/s (target_p in the trace).
name: roll_rate_mpc_target
description: Roll-rate MPC (Wang) under a steady-state target layer with output and input limits
plant:
  transfer_function:
    numerator: [1.1965]
    denominator: [0.0502, 1]
  inputs:
    - {name: delta_a, unit: deg}
  outputs:
    - {name: p, unit: deg/s}
disturbances:
  - name: D
    unit: "1"
    output: p
    filter:
      transfer_function: {numerator: [0.1], denominator: [0.01, 1]}
    measured: false
    signal: {type: step, time: 3, value: -10}
references:
  p: {type: step, time: 0, value: 5}
simulation:
  duration: 6
  sample_time: 0.1
controller:
  type: mpc
  prediction_horizon: 30
  control_horizon: 3
  output_weight: 1
  move_weight: 1
  constraints:
    p: {max: 4.8}
    delta_a: {min: -4.3, max: 4.3}
  target:
    enabled: true

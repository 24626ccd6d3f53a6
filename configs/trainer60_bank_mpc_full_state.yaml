# Discrete state-space MPC (Wang 2009 ch. 1-2) on the Trainer-60 lateral model (eq. 48): states
# v [m/s], p [rad/s], r [rad/s], phi [rad]; inputs delta_a, delta_r [rad]; outputs phi and v (the
# sideslip velocity, beta ~ v/U0 with U0 ~ 19 m/s). A bank-angle step 0 -> 30 deg (0.5236 rad) at
# t = 0 and back to 0 at t = 5 s with zero sideslip: the steady state is a turn with p = 0, r > 0.
# Full-state feedback (the plant model's state). Limits (docs/missions.md, "Typical limits"): aileron and
# rudder +-25 deg = +-0.436 rad, surface rate 3.5 rad/s (~200 deg/s) = 0.035 rad per 0.01 s sample,
# bank <= 45 deg = 0.785 rad on the first 15 predicted samples.
name: trainer60_bank_mpc_full_state
description: Discrete state-space MPC of bank angle with zero sideslip on the lateral model, eq. 48
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [1, 0, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: v, unit: m/s}]
references:
  phi: {type: sequence, times: [0, 5], values: [0.5236, 0]}
  v: 0
simulation: {duration: 10, sample_time: 0.01}
controller:
  type: mpc
  prediction_horizon: 60
  control_horizon: 5
  output_weight: {phi: 1, v: 0.1}
  move_weight: 0.01
  constraints:
    delta_a: {min: -0.436, max: 0.436, move_max: 0.035}
    delta_r: {min: -0.436, max: 0.436, move_max: 0.035}
    phi: {min: -0.785, max: 0.785}
  constraint_horizon: 15

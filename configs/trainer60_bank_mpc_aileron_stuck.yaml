# The bank manoeuvre of trainer60_bank_mpc.yaml (discrete MPC on the Kalman estimate from noisy phi
# and r, eq. 48), here to 15 deg (0.2618 rad, the zero-sideslip yaw rate 0.11112 rad/s) and back to
# wings level at t = 5 s, with the aileron jammed mid-turn (issue 13, docs/robustness.md "Faults"):
# at t = 3 s delta_a sticks where it is (type hold: 0.0226 rad, near the turn's trim deflection)
# and the fault detection tells the controller 0.1 s later. The MPC then runs its variant designed
# without the aileron (the surface leaves the prediction; its jammed deflection is an unmeasured
# input disturbance that the embedded integrator rejects) and the Kalman filter is fed the jammed
# position instead of the command: the rudder alone rolls the aircraft back to wings level, through
# the sideslip (dihedral L_v v and the yaw-roll coupling), in about 5 s instead of 1 s, at its
# limit most of the way. Wings level against the jammed aileron needs delta_r = +0.19 rad and a
# small sideslip in steady state; at 30 deg the same recovery would need more rudder than +-25 deg
# (eq. 48's steady state), which is why this mission banks to 15 deg. Undetected (--set
# faults.delta_a.detected=false) the controller winds the aileron it no longer has up to its limit
# and overshoots wings level.
name: trainer60_bank_mpc_aileron_stuck
description: Discrete MPC of bank and yaw rate on eq. 48, aileron jammed at 3 s, rudder takes over the bank
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 0, 1, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: r, unit: rad/s}]
references:
  phi: {type: sequence, times: [0, 5], values: [0.2618, 0]}
  r: {type: sequence, times: [0, 5], values: [0.11112, 0]}
simulation: {duration: 15, sample_time: 0.01}
seed: 48
sensors:
  r: {noise_std: 0.01}
  phi: {noise_std: 0.001745, quantization: 0.0001745}
estimator:
  type: kalman
  mode: steady_state
  measured: [phi, r]
  process_noise: [0.05, 0.01, 0.01, 0]
  measurement_noise: [3.0e-6, 1.0e-4]
controller:
  type: mpc
  prediction_horizon: 60
  control_horizon: 5
  output_weight: {phi: 1, r: 0.1}
  move_weight: 1
  constraints:
    delta_a: {min: -0.436, max: 0.436, move_max: 0.035}
    delta_r: {min: -0.436, max: 0.436, move_max: 0.035}
    phi: {min: -0.785, max: 0.785}
  constraint_horizon: 15
faults:
  delta_a: {type: hold, time: 3, detected: true, detection_delay: 0.1}

# Discrete state-space MPC (Wang 2009 ch. 1-2) on the Trainer-60 lateral model (eq. 48) with noisy
# sensors and a Kalman filter: the bank angle phi (AHRS) and the yaw rate r (gyro) are measured,
# with seeded white noise (sigma 0.1 deg = 0.001745 rad, quantised to 0.01 deg, and 0.01 rad/s);
# the steady-state Kalman filter of the ZOH model (gain by the DARE) estimates the sideslip v and the
# roll rate p, and the MPC forms its augmented state [dx_hat; y_m] from the estimate and the
# measured outputs. States v [m/s], p [rad/s], r [rad/s], phi [rad]; inputs delta_a, delta_r [rad];
# outputs phi and r. Task: bank 0 -> 30 deg (0.5236 rad) at t = 0 and back to 0 at t = 5 s with
# zero sideslip: the yaw-rate reference is that of the zero-sideslip turn of eq. 48 at 30 deg,
# r = 0.239421 rad/s (trim: v = p = 0, delta_a = 0.0719, delta_r = -0.0959 rad). Limits (docs/missions.md, "Typical limits"): aileron and
# rudder +-25 deg = +-0.436 rad, surface rate 3.5 rad/s (~200 deg/s) = 0.035 rad per 0.01 s sample,
# bank <= 45 deg = 0.785 rad on the first 15 predicted samples. The full-state version of the same
# controller (outputs phi and v) is trainer60_bank_mpc_full_state.yaml. Move weight 1 (0.01 there):
# with 0.01 the sensor noise drives the rudder (sigma 5 deg in level flight; 1.6 deg with 1).
name: trainer60_bank_mpc
description: Discrete MPC of bank angle and yaw rate on the Kalman estimate from noisy phi and r, eq. 48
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
  phi: {type: sequence, times: [0, 5], values: [0.5236, 0]}
  r: {type: sequence, times: [0, 5], values: [0.239421, 0]}
simulation: {duration: 10, sample_time: 0.01}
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

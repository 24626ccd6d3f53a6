# Plant/model mismatch (docs/robustness.md): trainer60_bank_mpc.yaml with the controller and its
# Kalman filter designed on a model whose roll damping L_p and aileron power L_delta_a are 30 % low
# (-13.9404 for -19.9149, -16.6802 for -23.8289: a roll mode at 13.9 1/s instead of 19.9, 30 % less
# roll acceleration per degree of aileron), as if identified at another airspeed. The plant is the
# eq. 48 aircraft of trainer60_bank_mpc.yaml, the same noise, limits and task. The MPC's augmented
# [dx; y] model integrates the output error, so the bank and yaw rate still settle without offset;
# compare the summaries of the two runs for the cost of the wrong model.
name: trainer60_bank_mpc_mismatch
description: trainer60_bank_mpc with the MPC and Kalman filter designed on a model with L_p and L_delta_a 30 % low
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
  model:
    state_space:
      A: [[-0.7724, 0, -18.9671, 9.0867],
          [1.9247, -13.9404, 7.7565, 0],
          [69.1314, -23.8689, -2.5966, 0],
          [0, 1, 0, 0]]
      B: [[0, 2.2582], [-16.6802, 1.5015], [-11.7532, -15.2855], [0, 0]]
      C: [[0, 0, 0, 1], [0, 0, 1, 0]]

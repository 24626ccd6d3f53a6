# The bank manoeuvre of trainer60_bank_mpc.yaml with a third sensor, the roll-rate gyro p, and the
# bank-angle sensor (AHRS) lost mid-turn (issue 13, docs/robustness.md "Faults"): at t = 3 s phi
# drops out and reads 0, and the AHRS flags its data invalid at once (detection delay 0). From then
# on the Kalman filter runs on p and r alone, taking over the estimate and covariance of the
# three-sensor filter (phi is carried by phi' = p; it is only weakly observable through the gravity
# term of v'), and the MPC receives the filter's bank angle C_phi x_hat in place of the dead
# reading. The roll-rate output only feeds the estimator (output weight 0, reference 0). With a
# detection delay of 0.02 s the two dead readings pull the estimate 0.05 rad off, which p and r do
# not correct (--set faults.phi.detection_delay=0.02). Undetected (--set faults.phi.detected=false)
# the MPC believes the aircraft is level at t = 3 s and rolls it over (phi beyond 2.5 rad).
name: trainer60_bank_mpc_phi_dropout
description: Discrete MPC on eq. 48, bank-angle sensor lost at 3 s, Kalman filter continues on p and r
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 0, 1, 0], [0, 1, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: r, unit: rad/s}, {name: p, unit: rad/s}]
references:
  phi: {type: sequence, times: [0, 5], values: [0.5236, 0]}
  r: {type: sequence, times: [0, 5], values: [0.239421, 0]}
  p: 0
simulation: {duration: 10, sample_time: 0.01}
seed: 48
sensors:
  r: {noise_std: 0.01}
  p: {noise_std: 0.01}
  phi: {noise_std: 0.001745, quantization: 0.0001745}
estimator:
  type: kalman
  mode: steady_state
  measured: [phi, r, p]
  process_noise: [0.05, 0.01, 0.01, 0]
  measurement_noise: [3.0e-6, 1.0e-4, 1.0e-4]
controller:
  type: mpc
  prediction_horizon: 60
  control_horizon: 5
  output_weight: {phi: 1, r: 0.1, p: 0}
  move_weight: 1
  constraints:
    delta_a: {min: -0.436, max: 0.436, move_max: 0.035}
    delta_r: {min: -0.436, max: 0.436, move_max: 0.035}
    phi: {min: -0.785, max: 0.785}
  constraint_horizon: 15
faults:
  phi: {type: dropout, time: 3, detected: true}

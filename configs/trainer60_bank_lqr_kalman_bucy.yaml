# trainer60_bank_lqr_kalman with the continuous Kalman–Bucy observer instead of the discrete
# filter (issue 15 item 4; the paper's observer eq. 47 read in continuous time, Octave's lqe): the
# LQR bank-angle autopilot on eq. 48 fed x_hat from p and phi. The same process-noise intensity W
# [unit^2/s]; the measurement noise is now an intensity [unit^2 s]: the per-sample variances of the
# discrete version times dt = 0.01 s (3e-5 (rad/s)^2 -> 3e-7, 1e-5 rad^2 -> 1e-7), matching the seeded
# sensor noise. Between samples the observer holds the last measurement (as the plant holds u), so
# x_hat(t_k) has seen the samples up to t_{k-1}: compare its error with the discrete filter's.
name: trainer60_bank_lqr_kalman_bucy
description: LQR on the Kalman-Bucy estimate from p and phi, bank step 0 -> 30 deg -> 0 on eq. 48
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 1, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: p, unit: rad/s}]
references:
  phi: {type: sequence, times: [0, 5], values: [0.5236, 0]}
simulation: {duration: 10, sample_time: 0.01}
controller:
  type: lqr
  design: discrete
  tracked_outputs: [phi]
  state_weight: [10, 0, 0, 0]
  output_weight: {phi: 10, p: 0}
  integral_weight: {phi: 30}
  input_weight: {delta_a: 1, delta_r: 1}
  constraints:
    delta_a: {min: -0.436, max: 0.436}
    delta_r: {min: -0.436, max: 0.436}
seed: 60
sensors:
  p: {noise_std: 0.0055}
  phi: {noise_std: 0.00316}
estimator:
  type: kalman_bucy
  measured: [p, phi]
  process_noise: [0.05, 0.01, 0.01, 0]
  measurement_noise: [3.0e-7, 1.0e-7]
analysis:
  flying_qualities:
    category: B
    states: {v: v, p: p, r: r, phi: phi}

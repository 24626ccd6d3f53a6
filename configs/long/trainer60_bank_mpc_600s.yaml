# A 10-minute version of trainer60_bank_mpc.yaml (issue 16, item 1): the same plant (eq. 48),
# noisy phi and r sensors, steady-state Kalman filter and constrained MPC, flown for 600 s at
# dt = 0.02 s (30 001 samples) through 60 alternating 30-degree bank turns (right, level, left,
# level, 10 s each). The horizons keep their length in seconds (P = 30 samples = 0.6 s, constraint
# horizon 8); the surface rate limit 3.5 rad/s is 0.07 rad per sample. The plant is propagated by
# the exact zero-order hold (integrator method zoh, docs/simulator.md): the figure of
# docs/performance.md, "Long missions", is measured on this file. No golden (10 MB of trace): the
# unit test tests/unit/io/test_long_missions.cpp runs it for 60 s against CVODE.
name: trainer60_bank_mpc_600s
description: 600 s of alternating 30 deg bank turns, MPC on the Kalman estimate, exact ZOH plant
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
  phi: {type: sequence, times: [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0, 170.0, 180.0, 190.0, 200.0, 210.0, 220.0, 230.0, 240.0, 250.0, 260.0, 270.0, 280.0, 290.0, 300.0, 310.0, 320.0, 330.0, 340.0, 350.0, 360.0, 370.0, 380.0, 390.0, 400.0, 410.0, 420.0, 430.0, 440.0, 450.0, 460.0, 470.0, 480.0, 490.0, 500.0, 510.0, 520.0, 530.0, 540.0, 550.0, 560.0, 570.0, 580.0, 590.0], values: [0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0, 0.5236, 0, -0.5236, 0]}
  r: {type: sequence, times: [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0, 170.0, 180.0, 190.0, 200.0, 210.0, 220.0, 230.0, 240.0, 250.0, 260.0, 270.0, 280.0, 290.0, 300.0, 310.0, 320.0, 330.0, 340.0, 350.0, 360.0, 370.0, 380.0, 390.0, 400.0, 410.0, 420.0, 430.0, 440.0, 450.0, 460.0, 470.0, 480.0, 490.0, 500.0, 510.0, 520.0, 530.0, 540.0, 550.0, 560.0, 570.0, 580.0, 590.0], values: [0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0, 0.239421, 0, -0.239421, 0]}
simulation:
  duration: 600
  sample_time: 0.02
  integrator: {method: zoh}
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
  prediction_horizon: 30
  control_horizon: 5
  output_weight: {phi: 1, r: 0.1}
  move_weight: 1
  constraints:
    delta_a: {min: -0.436, max: 0.436, move_max: 0.07}
    delta_r: {min: -0.436, max: 0.436, move_max: 0.07}
    phi: {min: -0.785, max: 0.785}
  constraint_horizon: 8

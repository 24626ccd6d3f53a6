# expect: faults.phi.detection_delay: must be >= 0 s
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -19.9149, 7.7565, 0], [69.1314, -23.8689, -2.5966, 0], [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 0, 1, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: r, unit: rad/s}]
references:
  phi: 0.2
simulation: {duration: 2, sample_time: 0.01}
estimator:
  type: kalman
  measured: [phi, r]
  process_noise: [0.05, 0.01, 0.01, 0]
  measurement_noise: [1.0e-6, 1.0e-4]
controller:
  type: mpc
  prediction_horizon: 30
  control_horizon: 3
faults:
  phi: {type: dropout, time: 1, detected: true, detection_delay: -1}

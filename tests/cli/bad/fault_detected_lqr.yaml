# expect: type mpc does and type lqr cannot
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
controller:
  type: lqr
  design: discrete
  tracked_outputs: [phi]
  output_weight: {phi: 10, r: 0}
  input_weight: {delta_a: 1, delta_r: 1}
faults:
  delta_a: {type: hold, time: 1, detected: true}

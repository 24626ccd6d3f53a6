# expect: disturbances[0].state: unknown state 'rr'; did you mean 'r'?
plant:
  state_space: {A: [[-1, 0], [1, -2]], B: [[1], [0]], C: [[0, 1]], D: [[0]]}
  states: [{name: p, unit: rad/s}, {name: r, unit: rad/s}]
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: r, unit: rad/s}]
references:
  r: 0.1
disturbances:
  - {name: moment, unit: rad/s^2, state: rr, signal: 1}
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: lqr

# expect: the path MPC (type: path_mpc) needs a state-space plant
plant:
  transfer_function: {numerator: [1], denominator: [1, 1]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: phi, unit: rad}]
references:
  phi: {type: step, time: 0, value: 0}
simulation: {duration: 3, sample_time: 0.02}
controller:
  type: path_mpc
  bank_state: phi
mission:
  airspeed: 19
  bank: phi
  path: {type: route, waypoints: [[0, 0], [800, 0]]}

# expoct: controller.max_bank: the bank limit must lie in [0, 90) deg
plant:
  state_space:
    A: [[-19.9149, 0], [1, 0]]
    B: [[-23.8289], [0]]
    C: [[0, 1]]
  states: [{name: p, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: phi, unit: rad}]
references:
  phi: {type: step, time: 0, value: 0}
simulation: {duration: 3, sample_time: 0.02}
controller:
  type: path_mpc
  bank_state: phi
  max_bank: 80
mission:
  airspeed: 19
  bank: phi
  path: {type: route, waypoints: [[0, 0], [800, 0]]}

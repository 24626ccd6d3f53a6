# expect: mission.intruders[0].start: is not used with a scripted `track`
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
mission:
  airspeed: 19
  bank: phi
  path: {type: route, waypoints: [[0, 0], [800, 0]]}
  intruders:
    - {name: a, radius: 40, start: [600, 0], track: {times: [0, 10], positions: [[600, 0], [400, 0]]}}

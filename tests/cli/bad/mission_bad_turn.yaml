# expect: mission.path.turn: must be 'fly-by' or 'fly-over'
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
simulation: {duration: 3, sample_time: 0.01}
controller:
  type: laguerre
  pole: 3
  terms: 4
  horizon: 3
  output_weight: 1
  rate_weight: 0.01
  state: measured
mission:
  airspeed: 19
  bank: phi
  path: {type: route, turn: flyby, waypoints: [[0, 0], [500, 0], [500, 500]]}

# A 10-minute version of mission_route_mpc.yaml (issue 11, item 9; issue 16, item 1): the same
# path MPC and Trainer-60 lateral model flying the 4-waypoint route closed into a circuit (about 7
# laps of 1463 m) for 600 s at dt = 0.02 s: 30 001 controller steps, with a mast (10 m radius, 5 m
# margin) on each of the first two legs, so that the keep-out rows of the MPC are active near them
# on every lap. The plant is propagated by
# integrator method zoh (the lateral model exact, north, east and heading by RK4 sub-steps of at
# most 5 ms; docs/simulator.md): docs/performance.md, "Long missions", is measured on this file.
# No golden (10 MB of trace): tests/unit/io/test_long_missions.cpp runs it for 60 s against CVODE.
name: mission_route_mpc_600s
description: 600 s on the closed 4-waypoint route past two masts, path MPC, exact-ZOH lateral model
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: v, unit: m/s}]
references:
  phi: {type: step, time: 0, value: 0}  # not used by path_mpc: the path is its reference
simulation:
  duration: 600
  sample_time: 0.02
  integrator: {method: zoh}
controller:
  type: path_mpc
  prediction_horizon: 300
  control_horizon: [1, 1, 2, 4, 8, 16, 32, 64, 172]
  bank_state: phi
  roll_rate_state: p
  sideslip_state: v
  cross_track_weight: 1
  heading_weight: 30
  sideslip_weight: 10
  move_weight: {delta_a: 1, delta_r: 1}
  constraints:
    delta_a: {min: -0.436, max: 0.436, rate_max: 3.5}
    delta_r: {min: -0.436, max: 0.436, rate_max: 3.5}
  max_bank: 45
  max_roll_rate: 85.94
mission:
  airspeed: 19
  wind: [0, 0]
  initial: {north: -60, east: -40, heading: 0}
  bank: phi
  path:
    type: route
    waypoints: [[0, 0], [400, 0], [400, 400], [0, 400]]
    turn: fly-by
    turn_radius: 80
    closed: true
  obstacles:  # a mast on each of the first two legs, passed on every lap (keep-out rows active)
    - {name: mast_south, type: disc, centre: [200, 0], radius: 10, margin: 5}
    - {name: mast_east, type: disc, centre: [400, 200], radius: 10, margin: 5}

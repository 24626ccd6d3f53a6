# Flight-path mission (issue 11) flown by the MPC path follower (controller type path_mpc;
# docs/path-mpc.md): one predictive controller from the lateral states and the position and heading
# to the surfaces, in place of the L1 + bank-autopilot cascade. Its model is the Trainer-60 lateral
# model (paper eq. 48: states v, p, r, phi; inputs delta_a, delta_r) extended by the path-relative
# errors e_y, e_psi, one design per path curvature; a 6 s horizon (300 samples of 0.02 s) in 9 move
# blocks; surfaces +-25 deg at 3.5 rad/s (hard), bank <= 45 deg and roll rate <= 1.5 rad/s (soft,
# exact penalty); keep-out regions and intruders as soft half-plane rows on e_y. The mission plant
# adds north, east and heading with psi_dot = (g/V) tan(phi), n_dot = V cos(psi) + w_N,
# e_dot = V sin(psi) + w_E (docs/missions.md). Calm air, V = 19 m/s.
# A straight 800 m leg with a mast standing on it: a keep-out disc of 10 m radius (5 m margin)
# centred on the leg at 400 m. The path follower leaves the line to pass it on the right (the side
# rule of docs/path-mpc.md for a region centred on the path) and returns; separation_mast records
# the signed distance to the inflated disc (> 0 outside).
name: mission_mast_mpc
description: MPC path follower passing a mast that stands on the leg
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
simulation: {duration: 50, sample_time: 0.02}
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
  prediction_times: [14, 18]  # predicted paths kept for `uavmpc plot --top-view`
mission:
  airspeed: 19
  wind: [0, 0]
  initial: {north: 0, east: -20, heading: 0}
  bank: phi
  path: {type: route, waypoints: [[0, 0], [800, 0]]}
  obstacles:
    - {name: mast, type: disc, centre: [400, 0], radius: 10, margin: 5}

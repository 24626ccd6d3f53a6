# Flight-path mission (issue 11) flown by the MPC path follower (controller type path_mpc;
# docs/path-mpc.md): one predictive controller from the lateral states and the position and heading
# to the surfaces, in place of the L1 + bank-autopilot cascade. Its model is the Trainer-60 lateral
# model (paper eq. 48: states v, p, r, phi; inputs delta_a, delta_r) extended by the path-relative
# errors e_y, e_psi, one design per path curvature; a 6 s horizon (300 samples of 0.02 s) in 9 move
# blocks; surfaces +-25 deg at 3.5 rad/s (hard), bank <= 45 deg and roll rate <= 1.5 rad/s (soft,
# exact penalty); keep-out regions and intruders as soft half-plane rows on e_y. The mission plant
# adds north, east and heading with psi_dot = (g/V) tan(phi), n_dot = V cos(psi) + w_N,
# e_dot = V sin(psi) + w_E (docs/missions.md). Calm air, V = 19 m/s.
# The route of mission_route_mpc.yaml in MODERATE Dryden turbulence (MIL-F-8785C, 100 m, 19 m/s,
# 2 m span, gusts faded in over 1 s), coupled through the air-relative terms of eq. 48 as in
# avoidance_lateral_moderate.yaml (v_g on v, p_g on p without the phi row, r_g on r without the v
# and phi rows; docs/missions.md "Gusts on a state-space plant"). The path MPC feeds back the true
# (gust-disturbed) state; the seed fixes the gust realisation.
name: mission_route_mpc_turbulent
description: MPC path follower flying the 4-waypoint route in moderate Dryden turbulence (seed 1)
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
simulation: {duration: 75, sample_time: 0.02}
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
turbulence:
  model: dryden_8785c
  severity: moderate
  altitude: 100
  airspeed: 19
  wingspan: 2
  fade_in: 1
  coupling:
    v: {state: v}
    p: {state: p, exclude: [phi]}
    r: {state: r, exclude: [v, phi]}
seed: 1

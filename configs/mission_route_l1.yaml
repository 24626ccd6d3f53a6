# Flight-path mission (issue 11) flown by the baseline cascade of ArduPilot and PX4: L1 nonlinear
# guidance (Park, Deyst & How 2004; period 17 s, damping 0.75, bank limit 45 deg: ArduPilot's
# defaults) commands the bank angle, and the discrete LQR bank autopilot of trainer60_bank_lqr.yaml
# (integral action on phi and v, at dt = 0.02 s) tracks it on the Trainer-60 lateral model (paper
# eq. 48: states v, p, r, phi; inputs delta_a, delta_r). The mission plant adds north, east and
# heading with psi_dot = (g/V) tan(phi), n_dot = V cos(psi) + w_N, e_dot = V sin(psi) + w_E
# (docs/missions.md). Calm air, V = 19 m/s.
# A 4-waypoint route with fly-by turns of 80 m radius; the aircraft starts 40 m left of the first
# leg's extension, heading north.
name: mission_route_l1
description: L1 + LQR bank loop flying a 4-waypoint fly-by route on eq. 48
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
  phi: {type: step, time: 0, value: 0}  # overwritten at every sample by the L1 guidance (mission.bank)
simulation: {duration: 75, sample_time: 0.02}
controller:
  type: lqr
  design: discrete
  tracked_outputs: [phi, v]
  output_weight: {phi: 10, p: 0, r: 0, v: 1}
  integral_weight: {phi: 30, v: 30}
  input_weight: {delta_a: 1, delta_r: 1}
  constraints:
    delta_a: {min: -0.436, max: 0.436}
    delta_r: {min: -0.436, max: 0.436}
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
guidance: {type: l1, period: 17, damping: 0.75, max_bank: 45}

# Collision-avoidance manoeuvre on the full Trainer-60 lateral model (eq. 48; states v [m/s],
# p [rad/s], r [rad/s], phi [rad]; inputs delta_a, delta_r [rad]; outputs phi, r) with the
# multivariable Laguerre MPC of laguerre_lateral, in MODERATE Dryden turbulence (MIL-F-8785C,
# 100 m, 19 m/s, 2 m span, W20 = 30 kt, gusts faded in over 1 s). Bank 0.35 rad (20 deg) away,
# reverse to -0.35 rad, level; the yaw-rate reference is the coordinated turn rate g tan(phi)/V
# (0.1885 rad/s at 0.35 rad), so the turn needs little rudder.
# Note: eq. 48's Dutch roll (6.1 Hz, zeta 0.078) responds strongly to the side gust v_g: expect
# yaw-rate excursions of several tenths of a rad/s in moderate turbulence.
# Gust coupling through the air-relative terms (docs/missions.md, "Gusts on a state-space plant"):
#   v_g: -A[:, v] v_g;  p_g: -A[:, p] p_g without the phi row (phi_dot = p is kinematic);
#   r_g: -A[:, r] r_g without the v row (the -U0 r term) and the phi row.
# Servos +-25 deg, 250 deg/s, 20 ms lag; MPC limits +-0.4 rad on both surfaces.
name: avoidance_lateral_moderate
description: Avoidance bank sequence on the lateral model eq. 48, moderate Dryden turbulence, Laguerre MPC
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867],
        [1.9247, -19.9149, 7.7565, 0],
        [69.1314, -23.8689, -2.5966, 0],
        [0, 1, 0, 0]]
    B: [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
    C: [[0, 0, 0, 1], [0, 0, 1, 0]]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
  inputs: [{name: delta_a, unit: rad}, {name: delta_r, unit: rad}]
  outputs: [{name: phi, unit: rad}, {name: r, unit: rad/s}]
references:
  phi:
    type: segments
    initial: 0
    segments:
      - {time: 0.5, type: ramp, value: 0.35, duration: 0.3}
      - {time: 2.5, type: ramp, value: -0.35, duration: 0.6}
      - {time: 4.5, type: ramp, value: 0, duration: 0.3}
  r:
    type: segments
    initial: 0
    segments:
      - {time: 0.5, type: ramp, value: 0.1885, duration: 0.3}
      - {time: 2.5, type: ramp, value: -0.1885, duration: 0.6}
      - {time: 4.5, type: ramp, value: 0, duration: 0.3}
simulation: {duration: 6, sample_time: 0.005}
controller:
  type: laguerre
  pole: 4
  terms: 4
  horizon: 2
  output_weight: 1
  rate_weight: 0.1
  constraints:
    delta_a: {min: -0.4, max: 0.4}
    delta_r: {min: -0.4, max: 0.4}
  state: measured
actuators:
  delta_a: {min: -0.4363, max: 0.4363, rate_max: 4.363, time_constant: 0.02}
  delta_r: {min: -0.4363, max: 0.4363, rate_max: 4.363, time_constant: 0.02}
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

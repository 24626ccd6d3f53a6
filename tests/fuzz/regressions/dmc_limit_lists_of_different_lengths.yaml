# The paper's section 7 / Fig. 4: roll-rate control of the Trainer-60 with the legacy MPC Toolbox
# `cmpc` (step-response DMC). Plant = controller model = +1.1965/(0.0502 s + 1) (the paper's sign;
# eq. 49 gives −1.1965, see docs/paper.md, Errata). Δt = 0.1 s, N = 60, P = 50, M = 5,
# output weight 1, move weight 1 ("R = [1 1]" read as uwt = 1), r = 5 deg/s from t = 0, 6 s.
name: paper_fig4
description: Paper Fig. 4 - roll-rate DMC (legacy cmpc), unconstrained, no disturbance
plant:
  transfer_function:
    numerator: [1.1965]
    denominator: [0.0502, 1]
  inputs:
    - {name: delta_a, unit: deg}
  outputs:
    - {name: p, unit: deg/s}
references:
  p: {type: step, time: 0, value: 5}
simulation:
  duration: 6
  sample_time: 0.1
controller:
  type: dmc
  model_horizon: 60
  prediction_horizon: 50
  control_horizon: 5
  output_weight: 1
  move_weight: 1
  constraints:
    delta_a: {min: [-4, -3], max: 4}

# The paper's two-layer structure (its Fig. 1) on the Fig. 4 task: a steady-state target
# calculation above the dynamic DMC layer. The 5 deg/s set-point lies above the output limit
# p <= 4.8 deg/s; after the disturbance of paper_fig4_disturbance (D = 10 through Y_d at t = 3 s)
# the aileron limit |delta_a| <= 4.3 deg decides instead: no steady state within it reaches
# 4.8 deg/s any more. Each sample the target layer finds the closest steady state the limits allow
# (target_p in the trace: 4.8, then the input limit's steady state) and the DMC tracks it, so the
# dynamic QP never asks for the unreachable. Compare with the same scenario without the target:
#   uavmpc compare configs/paper_fig4_target.yaml --variant "no target:controller.target.enabled=false"
name: paper_fig4_target
description: Paper Fig. 4 with a steady-state target layer under output and input limits
plant:
  transfer_function:
    numerator: [1.1965]
    denominator: [0.0502, 1]
  inputs:
    - {name: delta_a, unit: deg}
  outputs:
    - {name: p, unit: deg/s}
disturbances:
  - name: D
    unit: "1"
    output: p
    filter:
      transfer_function: {numerator: [0.1], denominator: [0.01, 1]}
    measured: false
    signal: {type: step, time: 3, value: -10}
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
    p: {max: 4.8}
    delta_a: {min: -4.3, max: 4.3}
  target:
    enabled: true

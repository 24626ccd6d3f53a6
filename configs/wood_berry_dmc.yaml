# The Wood-Berry binary distillation column (R. K. Wood and M. W. Berry, Chem. Eng. Sci. 28, 1973), the
# textbook multivariable plant with dead times: top and bottom compositions xd, xb [mol %] from the reflux
# and steam flows [lb/min], time in minutes. Its dead times differ within an input column (reflux reaches
# xd after 1 min but xb only after 7), so they cannot be input delays: uavmpc fans reflux out into two
# channels (1 and 7 min) beside steam's one (3 min), realises the three-channel matrix minimally (4
# states) and delays each channel on its own; the DMC's step responses are the elements' own. Set-point
# step of +1 mol % on xd at t = 1 min, then -0.5 mol % on xb at t = 60 min, with the flows within
# +-0.6 lb/min of their operating point (the xd step asks for more at first: reflux meets its limit).
# No set-point preview, so that each step is met when it comes (with it, the xb step is anticipated
# 30 samples ahead and moves xd by 8 % before it). uavmpc reads time in seconds: here a second
# stands for the model's minute (its summary says "s").
name: wood_berry_dmc
description: Wood-Berry column (per-element dead times 1, 3, 7 min), DMC, set-point steps on xd and xb
plant:
  transfer_function:
    numerator: [[[12.8], [-18.9]], [[6.6], [-19.4]]]
    denominator: [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]]
    dead_time: [[1, 3], [7, 3]]
  inputs: [{name: reflux, unit: lb/min}, {name: steam, unit: lb/min}]
  outputs: [{name: xd, unit: mol%}, {name: xb, unit: mol%}]
references:
  xd: {type: step, time: 1, value: 1}
  xb: {type: step, time: 60, value: -0.5}
simulation: {duration: 120, sample_time: 1}
controller:
  type: dmc
  model_horizon: 120
  prediction_horizon: 30
  control_horizon: 5
  preview: false
  output_weight: {xd: 1, xb: 1}
  move_weight: {reflux: 0.5, steam: 0.5}
  constraints:
    reflux: {min: -0.6, max: 0.6}
    steam: {min: -0.6, max: 0.6}

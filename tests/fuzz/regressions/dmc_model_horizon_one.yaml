# Fuzzer finding (seed 1, 2026-12-23): a DMC with model_horizon 1 loaded, but its --print-config
# (which writes `integrating_outputs: []`) was refused with "model_horizon: must be >= 2 when an
# output is integrating": the check fired on the key's presence, not on an integrating output.
plant:
  transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}
  inputs: [{name: delta_a, unit: deg}]
  outputs: [{name: p, unit: deg/s}]
references:
  p: {type: step, time: 0, value: 5}
simulation: {duration: 2, sample_time: 0.1}
controller:
  type: dmc
  model_horizon: 1
  prediction_horizon: 10
  control_horizon: 2

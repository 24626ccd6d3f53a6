# expect: references.p.segments[0].duration: is required but missing
plant: {transfer_function: {numerator: [1], denominator: [1, 1]}, inputs: [{name: u, unit: deg}], outputs: [{name: p, unit: deg}]}
simulation: {duration: 2, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 10, control_horizon: 2, output_weight: 1, move_weight: 1}
references:
  p: {type: segments, segments: [{type: ramp, time: 1, value: 1}]}

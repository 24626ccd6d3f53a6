# expect: references.p.value: a ramp given by its final 'value' needs a 'duration'
plant: {transfer_function: {numerator: [1], denominator: [1, 1]}, inputs: [{name: u, unit: deg}], outputs: [{name: p, unit: deg}]}
simulation: {duration: 2, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 10, control_horizon: 2, output_weight: 1, move_weight: 1}
references:
  p: {type: ramp, value: 2}

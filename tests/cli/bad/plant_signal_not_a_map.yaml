# expect: plant.inputs[0]: must be a map with 'name' and 'unit' (got 'u')
plant: {transfer_function: {numerator: [1], denominator: [1, 1]}, inputs: [u], outputs: [{name: p, unit: deg}]}
references: {p: 5}
simulation: {duration: 1, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 10, control_horizon: 2, output_weight: 1, move_weight: 1}

# expect: plant: plant needs exactly one of 'transfer_function' or 'state_space' (got neither)
plant: {inputs: [{name: u, unit: deg}], outputs: [{name: p, unit: deg}]}
references: {p: 5}
simulation: {duration: 1, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 10, control_horizon: 2, output_weight: 1, move_weight: 1}

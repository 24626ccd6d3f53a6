# expect: plant.states: the model has 1 states but 2 are named
plant: {state_space: {A: [[-1]], B: [[1]], C: [[1]]}, inputs: [{name: u, unit: deg}], outputs: [{name: p, unit: deg}], states: [{name: a}, {name: b}]}
references: {p: 5}
simulation: {duration: 1, sample_time: 0.1}
controller: {type: dmc, model_horizon: 60, prediction_horizon: 10, control_horizon: 2, output_weight: 1, move_weight: 1}

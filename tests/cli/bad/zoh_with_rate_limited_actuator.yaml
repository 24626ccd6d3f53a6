# expect: actuators.delta_a: has a rate limit or a servo lag, an ODE state that simulation.integrator.method zoh cannot propagate
plant:
  transfer_function:
    numerator: [1.1965]
    denominator: [0.0502, 1]
  inputs:
    - {name: delta_a, unit: deg}
  outputs:
    - {name: p, unit: deg/s}
simulation:
  duration: 6
  sample_time: 0.1
  integrator: {method: zoh}
controller:
  type: dmc
  model_horizon: 60
references:
  p: {type: step, value: 5}
actuators:
  delta_a: {min: -20, max: 20, rate_max: 50}

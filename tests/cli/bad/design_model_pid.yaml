# expect: controller.model: is not used by pid: its gains are given, it is designed from no model
plant:
  transfer_function: {numerator: [1], denominator: [1, 3]}
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
references:
  p: 1
simulation: {duration: 1, sample_time: 0.01}
controller:
  type: pid
  inner: {output: p, input: delta_a, kp: 0.5}
  model:
    transfer_function: {numerator: [1.2], denominator: [1, 3]}

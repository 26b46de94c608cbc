# rule: 2
# expect: finite number
# at: .nan
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: sine, body: sun1, amplitude: 1.0, frequency: 50, phase: .nan}  # <- error
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

# rule: 2
# expect: give a whole number
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
contact_refinement: "4"  # <- error
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: ramp, body: sun1, start: 0.0, end: 0.01, initial: 0.0, final: 2.0}
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

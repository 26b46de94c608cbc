# rule: 2
# expect: is not finite
# hint: finite
# error-in: nan_cell.csv
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: table, body: sun1, file: nan_cell.csv}
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

# rule: 7
# expect: needs two cells
# error-in: one_column.csv
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: table, body: sun1, file: one_column.csv}
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

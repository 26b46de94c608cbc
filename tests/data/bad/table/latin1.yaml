# rule: 4
# expect: not UTF-8
# hint: UTF-8
# error-in: latin1.csv
title: a bad scenario
transmission: ../../good/minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
initial_speeds: {sun1: 10.0}
torques:
  - {type: table, body: sun1, file: latin1.csv}
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

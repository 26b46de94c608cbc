# Minimal valid scenario: the minimal set driven from its sun, ring held, carrier loaded.
title: minimal scenario
transmission: minimal.yaml
duration: 0.02
step: 1.0e-4
sample_rate: 1000
initial_engaged: [B_ring]
torques:
  - {type: table, body: sun1, file: torque.csv}
loads:
  - {type: viscous, body: carrier1, coefficient: 0.05}

# rule: 5
# warn: a neutral state, not a gear
title: the ring brake is never applied, so the sun spins the planets and nothing else
transmission: ../good/minimal.yaml
duration: 0.02
initial_engaged: []  # <- warning
torques:
  - {type: constant, body: sun1, value: 1.0}

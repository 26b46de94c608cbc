# rule: 5
# warn: the run ends with no element engaged
title: the ring brake is released halfway and never applied again
transmission: ../good/minimal.yaml
duration: 0.02
initial_engaged: [B_ring]
torques:
  - {type: constant, body: sun1, value: 1.0}
schedule:
  - {time: 0.01, release: [B_ring]}  # <- warning

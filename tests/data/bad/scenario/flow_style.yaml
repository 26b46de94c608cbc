# rule: 7
# expect: unknown field 'torque'
# at: torque
{title: flow style scenario, transmission: ../../good/minimal.yaml, duration: 0.02,
  initial_engaged: [B_ring], torque: []}  # <- error

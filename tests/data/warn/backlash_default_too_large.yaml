# rule: 5
# warn: backlash 0.0005 m is 3.33 % of the base radius 0.015 m
title: a mesh_defaults backlash of 0.5 mm on a 15 mm planet
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: carrier, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}

mesh_defaults: {stiffness: 3.0e8, backlash: 5.0e-4}  # <- warning

planetary_sets:
  - id: set1
    carrier: carrier1
    members: {sun: sun1, planet: planet1, ring: ring1}
    planets: 3
    radii: {sun: 0.02, planet: 0.015, ring: 0.05}

brakes:
  - {id: B_ring, body: ring1}

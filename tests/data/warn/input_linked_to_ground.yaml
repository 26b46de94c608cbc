# rule: 5
# warn: the input 'sun1' is linked to ground
title: the input linked to the housing
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: carrier, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}

planetary_sets:
  - id: set1
    carrier: carrier1
    members: {sun: sun1, planet: planet1, ring: ring1}
    planets: 3
    radii: {sun: 0.02, planet: 0.015, ring: 0.05}
    meshes:
      sun_planet: {stiffness: 2.56e8, damping: 820}
      ring_planet: {stiffness: 3.87e8, damping: 820}

links:
  - {id: L_fix, between: [sun1, ground]}  # <- warning

brakes:
  - {id: B_ring, body: ring1}

# rule: 5
# warn: 'carrier1' is a ring but is used as carrier
title: a body of kind ring used as the carrier
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: ring, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}

planetary_sets:
  - id: set1
    carrier: carrier1  # <- warning
    members: {sun: sun1, planet: planet1, ring: ring1}
    planets: 3
    radii: {sun: 0.02, planet: 0.015, ring: 0.05}
    meshes:
      sun_planet: {stiffness: 2.56e8, damping: 820}
      ring_planet: {stiffness: 3.87e8, damping: 820}

brakes:
  - {id: B_ring, body: ring1}

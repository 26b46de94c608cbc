# rule: 5
# expect: = 0.06375 m in set 'set2' but module·(sun + planet)/2 = 0.002·(30 + 21)/2
# hint: module
# at: 21
title: a planet shared by two sets, the same teeth but another module in the second
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: carrier, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}
  - {id: sun2, kind: sun, inertia: 1.0e-4}
  - {id: ring2, kind: ring, inertia: 1.2e-2}

planetary_sets:
  - id: set1
    carrier: carrier1
    members: {sun: sun1, planet: planet1, ring: ring1}
    planets: 3
    teeth: {sun: 30, planet: 21, ring: 72}
    module: 0.002
    meshes:
      sun_planet: {stiffness: 2.56e8, damping: 820}
      ring_planet: {stiffness: 3.87e8, damping: 820}
  - id: set2
    carrier: carrier1
    members: {sun: sun2, planet: planet1, ring: ring2}
    planets: 3
    teeth: {sun: 30, planet: 21, ring: 72}  # <- error
    module: 0.0025
    meshes:
      sun_planet: {stiffness: 2.56e8, damping: 820}
      ring_planet: {stiffness: 3.87e8, damping: 820}

brakes:
  - {id: B_ring, body: ring1}

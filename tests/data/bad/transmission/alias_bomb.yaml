# rule: 3
# expect: expands, through aliases
# hint: aliases
title: minimal simple planetary set
notes:
  - &a0 [x, x, x, x, x, x, x, x, x]
  - &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
  - &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
  - &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
  - &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]
  - &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]  # <- error
  - &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]
  - &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]
  - &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]
  - &a9 [*a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8]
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

brakes:
  - {id: B_ring, body: ring1}

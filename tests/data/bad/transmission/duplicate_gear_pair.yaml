# rule: 5
# expect: gear pair 'pair2' repeats 'pair1'
# hint: double the mesh stiffness
# at: [
title: the same fixed-axis gear pair written twice, gears in the other order
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: carrier, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}
  - {id: gear_a, kind: other, inertia: 1.0e-4}
  - {id: gear_b, kind: other, inertia: 4.0e-4}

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

gear_pairs:
  - {id: pair1, gears: [gear_a, gear_b], radii: {gear_a: 0.02, gear_b: 0.04}, mesh: {stiffness: 1.0e8}}
  - {id: pair2, gears: [gear_b, gear_a], radii: {gear_a: 0.02, gear_b: 0.04}, mesh: {stiffness: 1.0e8}}  # <- error

links:
  - {id: L_a, between: [gear_a, carrier1]}

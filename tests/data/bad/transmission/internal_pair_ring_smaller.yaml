# rule: 5
# expect: the internal gear 'ring_b' (radius 0.01 m) is no larger than 'pinion_a'
# hint: swap the gears
# at: 0.01
title: an internal gear pair whose ring is smaller than its pinion
input: sun1
output: carrier1

bodies:
  - {id: sun1, kind: sun, inertia: 1.0e-4}
  - {id: planet1, kind: planet, inertia: 2.0e-5}
  - {id: carrier1, kind: carrier, inertia: 3.0e-3}
  - {id: ring1, kind: ring, inertia: 1.2e-2}
  - {id: pinion_a, kind: other, inertia: 1.0e-4}
  - {id: ring_b, kind: ring, inertia: 4.0e-4}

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
  - id: pair1
    type: internal
    gears: [pinion_a, ring_b]
    radii: {pinion_a: 0.02, ring_b: 0.01}  # <- error
    mesh: {stiffness: 1.0e8}

links:
  - {id: L_a, between: [pinion_a, carrier1]}

# rule: 5
# expect: the ring (40 teeth) is no larger than the planet (40 teeth)
# hint: more teeth
# at: 40
title: a ring with as many teeth as its planet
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
    teeth: {sun: 20, planet: 40, ring: 40}  # <- error
    module: 0.002
    meshes:
      sun_planet: {stiffness: 2.56e8, damping: 820}
      ring_planet: {stiffness: 3.87e8, damping: 820}

brakes:
  - {id: B_ring, body: ring1}

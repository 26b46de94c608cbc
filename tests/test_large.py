"""The rigid view of large transmissions against Willis ratios multiplied out by hand.

The transmissions are the chains of benchmarks/bench_large.py (its ``chain_yaml`` writes the
file; only the file is used from it). For ``chain_yaml(n, b)`` with b even, as typed here from
its description: sets 1..b come in pairs (2j−1, 2j) sharing sun and carrier, brake Bk holding
ring k; sets b+1..n have their ring linked to ground, the last set n and every second one
before it a reduction (sun in, carrier out), the others an overdrive (carrier in, sun out);
each stage's output is linked to the next stage's input, the input is sun 1 and the output
carrier n.

Everything expected is computed here from the tooth counts in the file, with the simple-set
Willis equation  Z_s ω_s + Z_r ω_r = (Z_s + Z_r) ω_c  and the sun–planet mesh
Z_s (ω_s − ω_c) + Z_p (ω_p − ω_c) = 0; torques from the set's equilibrium, whose external
torques are proportional to (Z_s, Z_r, −(Z_s + Z_r)) (see tests/test_kinematics.py).
"""

from __future__ import annotations

import itertools
import math
import sys
from fractions import Fraction as F
from pathlib import Path

import pytest

import plantrain as pt
from plantrain import structure
from plantrain.analysis.kinematics import (
    MAX_ENUMERATED_ELEMENTS,
    analyse_all,
    analyse_state,
    rigid_model,
    state_count,
)
from plantrain.config.schema import Transmission

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_large import chain_yaml  # noqa: E402


def teeth(t: Transmission) -> dict[int, dict[str, int]]:
    return {int(ps.id[2:]): dict(ps.teeth) for ps in t.planetary_sets}


def stage_plan(n_sets: int, n_brakes: int) -> list[tuple[str, tuple[int, ...]]]:
    """The stages as the module docstring describes them (n_brakes even)."""
    plan: list[tuple[str, tuple[int, ...]]] = [
        ("pair", (k, k + 1)) for k in range(1, n_brakes + 1, 2)
    ]
    for k in range(n_brakes + 1, n_sets + 1):
        plan.append(("down" if (n_sets - k) % 2 == 0 else "up", (k,)))
    return plan


def expected_kind(plan, engaged) -> str:
    """Stage by stage from the input: the shaft into a stage turns with the input (driven), is
    free, or stands (held). A pair with one brake on passes its state on (a reduction of a
    driven shaft, a free or held one stays so); with none, its carrier is free whatever its
    sun does; with both, sun and carrier stand: the input is tied up if the sun was driven,
    else the shaft after the pair is held. Fixed stages pass the state on."""
    on = {int(e[1:]) for e in engaged}
    flow = "driven"
    for role, ks in plan:
        if role != "pair":
            continue
        n_on = sum(k in on for k in ks)
        if n_on == 0:
            flow = "free"
        elif n_on == 2:
            if flow == "driven":
                return "tie-up"
            flow = "held"
    return {"driven": "drive", "free": "neutral", "held": "output-held"}[flow]


def stage_ratio(z: dict[str, int], role: str) -> F:
    """ω_in/ω_out of a simple set with its ring held: sun in (role down) or carrier in (up)."""
    down = 1 + F(z["ring"], z["sun"])
    return 1 / down if role == "up" else down


def walk(plan, z, engaged):
    """For a drive: each stage's (role, working set, ratio before it, ratio after it)."""
    on = {int(e[1:]) for e in engaged}
    before = F(1)
    out = []
    for role, ks in plan:
        k = next(k for k in ks if k in on) if role == "pair" else ks[0]
        after = before * stage_ratio(z[k], "down" if role == "pair" else role)
        out.append((role, ks, k, before, after))
        before = after
    return out


# --------------------------------------------------------------------------- 200 sets


@pytest.fixture(scope="module")
def big():
    t = pt.loads(chain_yaml(200, 10), "chain-200-10").transmission
    g = structure.build_graph(t)
    return t, g, analyse_all(g)


def test_every_state_of_200_sets_and_10_brakes(big):
    """All 1024 states classified by the stage rule; each of the 32 drives has the exact ratio
    the product of the 200 stage ratios gives, and the float ratio is that fraction."""
    t, g, results = big
    plan = stage_plan(200, 10)
    z = teeth(t)
    assert state_count(g) == state_count(t) == 1024
    assert len(results) == 1024
    assert len({r.engaged for r in results}) == 1024
    drives = 0
    for r in results:
        kind = expected_kind(plan, r.engaged)
        assert r.kind == kind, r.engaged
        if kind != "drive":
            assert r.ratio is None and r.ratio_exact is None
            continue
        drives += 1
        ratio = walk(plan, z, r.engaged)[-1][4]
        assert r.ratio_exact == ratio, r.engaged
        assert r.ratio == float(ratio)
        assert r.dof == 1 and not r.indeterminate and r.idle == ()
        assert r.output_torque == pytest.approx(float(ratio), rel=1e-9)
    assert drives == 32


def test_a_drive_of_200_sets_in_detail(big):
    """B1 B4 B5 B8 B9: the speed of every stage's output is 1/(ratio so far); the numbers of
    the exact ratio are the ones the product gives (they are long: 200 factors)."""
    t, g, results = big
    state = ("B1", "B4", "B5", "B8", "B9")
    r = next(r for r in results if r.engaged == state)
    steps = walk(stage_plan(200, 10), teeth(t), state)
    for role, ks, k, _, after in steps:
        out = f"c{ks[0]}" if role in ("pair", "down") else f"s{k}"
        assert r.speeds[out] == pytest.approx(float(1 / after), rel=1e-9), out
        assert r.speeds[f"r{k}"] == 0.0
    assert r.ratio_exact == steps[-1][4]
    assert r.housing_torque == pytest.approx(1 - float(steps[-1][4]), rel=1e-9)


# --------------------------------------------------------------------------- 40 sets


@pytest.fixture(scope="module")
def mid():
    t = pt.loads(chain_yaml(40, 6), "chain-40-6").transmission
    return t, structure.build_graph(t)


@pytest.mark.parametrize("state", [("B1", "B3", "B5"), ("B2", "B3", "B6"), ("B1", "B4", "B6")])
def test_speeds_slips_and_torques_of_40_sets(mid, state):
    t, g = mid
    z = teeth(t)
    r = analyse_state(rigid_model(g), state)
    assert r.kind == "drive"
    steps = walk(stage_plan(40, 6), z, state)
    for role, ks, k, before, after in steps:
        zs, zp, zr = z[k]["sun"], z[k]["planet"], z[k]["ring"]
        w_in, w_out = 1 / before, 1 / after
        w_s, w_c = (w_in, w_out) if role in ("pair", "down") else (w_out, w_in)
        assert r.speeds[f"s{k}"] == pytest.approx(float(w_s), rel=1e-9)
        assert r.speeds[f"c{k}"] == pytest.approx(float(w_c), rel=1e-9)
        assert r.speeds[f"r{k}"] == 0.0
        w_p = w_c - F(zs, zp) * (w_s - w_c)
        assert r.speeds[f"p{k}"] == pytest.approx(float(w_p), rel=1e-9)
        # sun torque (external, on the sun) and its mesh force F = T_sun / r_base,sun
        t_sun = before if role in ("pair", "down") else -after
        r_sun = 0.002 * zs * math.cos(math.radians(20.0)) / 2
        force = r.mesh_forces[f"PS{k}.sun_planet"]
        assert force == pytest.approx(float(t_sun) / r_sun, rel=1e-9)
        if role != "pair":
            continue
        # the brake on: the torque it applies to the ring, T_s·Z_r/Z_s
        assert r.reactions[f"B{k}"] == pytest.approx(float(before * F(zr, zs)), rel=1e-9)
        # the other set of the pair turns its ring freely and carries nothing
        (other,) = [j for j in ks if j != k]
        zs2, zr2 = z[other]["sun"], z[other]["ring"]
        w_r = ((zs2 + zr2) * w_c - zs2 * w_s) / zr2
        assert r.speeds[f"r{other}"] == pytest.approx(float(w_r), rel=1e-9)
        assert r.slips[f"B{other}"] == pytest.approx(float(w_r), rel=1e-9)
        assert r.mesh_forces[f"PS{other}.sun_planet"] == pytest.approx(0.0, abs=1e-6)
    assert set(r.reactions) == set(state)
    assert r.output_torque == pytest.approx(float(steps[-1][4]), rel=1e-9)
    assert r.housing_torque == pytest.approx(1 - float(steps[-1][4]), rel=1e-9)


def test_radii_instead_of_teeth_give_the_same_classes_and_float_ratios():
    """The same chain with base radii (1 mm per tooth): nothing exact, floats only."""
    z = teeth(pt.loads(chain_yaml(40, 6)).transmission)
    results = analyse_all(
        structure.build_graph(pt.loads(chain_yaml(40, 6, radii=True)).transmission)
    )
    plan = stage_plan(40, 6)
    assert len(results) == 64
    drives = 0
    for r in results:
        assert r.kind == expected_kind(plan, r.engaged), r.engaged
        assert r.ratio_exact is None
        if r.kind == "drive":
            ratio = walk(plan, z, r.engaged)[-1][4]
            assert r.ratio == pytest.approx(float(ratio), rel=1e-9)
            drives += 1
    assert drives == 2**3  # one brake of each of the three pairs


# --------------------------------------------------------------------------- other paths


def test_redundant_base_rows_share_the_load_at_minimum_norm():
    """Two rigid shafts between the input body and the sun: one is redundant (the base rows
    are dependent), so every drive is indeterminate by one, and the minimum-norm split puts
    half of the unit input torque in each shaft."""
    text = """
title: one set driven through two parallel shafts
input: in
output: c
bodies:
  - {id: in, kind: shaft, inertia: 1.0e-3}
  - {id: s, kind: sun, inertia: 1.0e-4}
  - {id: p, kind: planet, inertia: 2.0e-5}
  - {id: c, kind: carrier, inertia: 3.0e-3}
  - {id: r, kind: ring, inertia: 1.2e-2}
mesh_defaults: {stiffness: 3.0e8}
planetary_sets:
  - {id: S, carrier: c, members: {sun: s, planet: p, ring: r}, planets: 3,
     teeth: {sun: 30, planet: 21, ring: 72}, module: 0.002}
shafts:
  - {id: k1, between: [in, s], stiffness: 1.0e4}
  - {id: k2, between: [in, s], stiffness: 3.0e4}
brakes:
  - {id: B, body: r}
"""
    r = analyse_state(rigid_model(structure.build_graph(pt.loads(text).transmission)), ["B"])
    assert r.kind == "drive" and r.ratio_exact == 1 + F(72, 30)
    assert r.indeterminate and r.redundancy == 1
    assert r.shaft_torques["k1"] == pytest.approx(0.5, rel=1e-12)
    assert r.shaft_torques["k2"] == pytest.approx(0.5, rel=1e-12)
    assert r.reactions["B"] == pytest.approx(72 / 30, rel=1e-12)
    assert r.output_torque == pytest.approx(1 + 72 / 30, rel=1e-12)


def test_state_count_is_two_to_the_elements():
    for text, n in ((chain_yaml(12, 4), 4), (chain_yaml(9, 3), 3), (chain_yaml(5, 0), 0)):
        t = pt.loads(text).transmission
        assert state_count(t) == state_count(structure.build_graph(t)) == 2**n
    assert isinstance(MAX_ENUMERATED_ELEMENTS, int) and 10 <= MAX_ENUMERATED_ELEMENTS <= 20


def test_odd_brake_count_single_brake_set():
    """chain_yaml(9, 3): a pair (sets 1, 2), then set 3 alone with brake B3 on its ring."""
    t = pt.loads(chain_yaml(9, 3)).transmission
    z = teeth(t)
    results = {r.engaged: r for r in analyse_all(structure.build_graph(t))}
    for a, b3 in itertools.product(("B1", "B2"), (True, False)):
        state = (a, "B3") if b3 else (a,)
        r = results[state]
        if not b3:
            assert r.kind == "neutral"
            continue
        k = int(a[1:])
        ratio = stage_ratio(z[k], "down") * stage_ratio(z[3], "down")
        for j in range(4, 10):
            ratio *= stage_ratio(z[j], "down" if (9 - j) % 2 == 0 else "up")
        assert r.kind == "drive" and r.ratio_exact == ratio

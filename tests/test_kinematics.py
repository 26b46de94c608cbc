"""The rigid view (plantrain.analysis.kinematics) against Willis equations written out by hand.

Every expected value here comes from the test itself: the Willis equation of each set typed
below, tooth counts and radii typed from the YAML files (configs/zf_8hp70.yaml,
configs/zf_6hp26.yaml, the ev-mst preset = the paper's Table II) and the published ratios.
Nothing is computed by plantrain's own formulas.

Willis equations used (ω relative to the input speed):

- simple set:        Z_s ω_s + Z_r ω_r = (Z_s + Z_r) ω_c      (ω_s − ω_c = −Z_r/Z_s (ω_r − ω_c))
- double pinion:     Z_s ω_s − Z_r ω_r = (Z_s − Z_r) ω_c      (ω_s − ω_c = +Z_r/Z_s (ω_r − ω_c))
- Ravigneaux, small sun (short + long pinion): as the double pinion with Z_s = Z_ss,
  large sun (long pinion only): as the simple set with Z_s = Z_sl.

The same holds with base radii in place of tooth counts (ev-mst gives radii).

Torque conventions (plantrain's, from the StateResult docs, checked below): external
torques on a set's members in equilibrium are proportional to the Willis coefficients,
(T_s, T_r, T_c) = μ·(Z_s, Z_r, −(Z_s + Z_r)) for a simple set (virtual work: Σ T·δθ = 0
for every motion the Willis equation allows). A brake's reaction is the torque it applies
to its body; a clutch's is the torque on its first body; ``housing_torque`` is the torque
the housing receives, so it is minus the torques the ground applies to the bodies.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

import numpy as np
import pytest

import plantrain as pt
from plantrain import examples, structure
from plantrain.analysis.kinematics import analyse_all, analyse_state, gear_table, rigid_model

# --------------------------------------------------------------------------- helpers


def fraction_null_space(eqs: list[dict[str, F]], unknowns: list[str]) -> list[dict[str, F]]:
    """Basis of the solutions of Σ coef·ω = 0 (each eq a dict), by rational elimination."""
    rows = [[F(e.get(u, 0)) for u in unknowns] for e in eqs]
    n = len(unknowns)
    pivots: list[int] = []
    r = 0
    for c in range(n):
        p = next((i for i in range(r, len(rows)) if rows[i][c] != 0), None)
        if p is None:
            continue
        rows[r], rows[p] = rows[p], rows[r]
        piv = rows[r][c]
        rows[r] = [x / piv for x in rows[r]]
        for i in range(len(rows)):
            if i != r and rows[i][c] != 0:
                f = rows[i][c]
                rows[i] = [a - f * b for a, b in zip(rows[i], rows[r])]
        pivots.append(c)
        r += 1
    basis = []
    for free in (c for c in range(n) if c not in pivots):
        v = [F(0)] * n
        v[free] = F(1)
        for i, pc in enumerate(pivots):
            v[pc] = -rows[i][free]
        basis.append(dict(zip(unknowns, v)))
    return basis


def classify(eqs, unknowns, inp, out):
    """The class of a state (docs' definitions) and, for a drive, ω_in/ω_out exactly."""
    basis = fraction_null_space(eqs, unknowns)
    if all(v[inp] == 0 for v in basis):
        return "tie-up", None
    if all(v[out] == 0 for v in basis):
        return "output-held", None
    ref = next(v for v in basis if v[inp] != 0)
    mu = ref[out] / ref[inp]
    if mu == 0 or any(v[out] != mu * v[inp] for v in basis):
        return "neutral", None
    return "drive", 1 / mu


def simple(s, c, r, zs, zr):
    """Willis of a simple set: Z_s ω_s + Z_r ω_r − (Z_s + Z_r) ω_c = 0."""
    return {s: F(zs), r: F(zr), c: -F(zs) - F(zr)}


def double(s, c, r, zs, zr):
    """Willis with one extra planet in the path: Z_s ω_s − Z_r ω_r − (Z_s − Z_r) ω_c = 0."""
    return {s: F(zs), r: -F(zr), c: -F(zs) + F(zr)}


def same(a, b):
    return {a: F(1), b: F(-1)}


def held(a):
    return {a: F(1)}


def base_radius(module, z, alpha_deg=20.0):
    return module * z * math.cos(math.radians(alpha_deg)) / 2


# Mesh layouts typed by hand: mesh name -> (role a, role b, +1 external / −1 internal).
# A mesh's compression is δ = r_a(θ_a − θ_c) + sign·r_b(θ_b − θ_c); a compressive force
# F acts on gear a with −F·r_a, on gear b with −F·sign·r_b, on the carrier with
# +F·(r_a + sign·r_b).
LAYOUT = {
    "simple": {"sun_planet": ("sun", "planet", 1), "ring_planet": ("ring", "planet", -1)},
    "double-pinion": {
        "sun_planet": ("sun", "planet_inner", 1),
        "planet_planet": ("planet_inner", "planet_outer", 1),
        "ring_planet": ("ring", "planet_outer", -1),
    },
    "ravigneaux": {
        "sun_short": ("sun_short", "planet_short", 1),
        "planet_planet": ("planet_short", "planet_long", 1),
        "sun_long": ("sun_long", "planet_long", 1),
        "ring_planet": ("ring", "planet_long", -1),
    },
}

# plantrain reports mesh forces as the elastic model's compressive force n·k·δ and shaft
# torques as its twist torque k·(θ_a − θ_b) (checked against the stiff limit below).
MESH_SIGN = 1.0
SHAFT_SIGN = 1.0


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def ev():
    g = structure.build_graph(pt.load("ev-mst").transmission)
    return g, analyse_all(g)


@pytest.fixture(scope="module")
def hp8():
    g = structure.build_graph(pt.load("configs/zf_8hp70.yaml").transmission)
    return g, analyse_all(g)


@pytest.fixture(scope="module")
def hp6():
    g = structure.build_graph(pt.load("configs/zf_6hp26.yaml").transmission)
    return g, analyse_all(g)


def by_state(results):
    return {frozenset(r.engaged): r for r in results}


# --------------------------------------------------------------------------- ev-mst

# Table II radii: set 1 (u1, o1) and set 2 (u2, o2).
RS1, RR1 = 0.0239, 0.0716
RS2, RR2 = 0.0358, 0.0597
R_SET1 = 1 + RR1 / RS1  # sun in, carrier out, ring held
R_SET2 = 1 + RR2 / RS2
UNDER = {"C_cu": 1.0, "C_ru1": R_SET1, "C_ru2": R_SET2}  # ω_sun / ω_carrier
OVER = {"C_co": 1.0, "C_ro1": R_SET1, "C_ro2": R_SET2}  # ω_sun / ω_carrier as well


def ev_rule(engaged):
    """Class of an ev-mst state, derived train by train.

    The underdrive train relates its sun (input) and the common carrier: no element leaves
    them independent, one fixes ω_c = ω_in / R_u, two or more hold sun and carrier (two
    different ratios at once, or a ratio with a held member). Likewise the overdrive train
    for the carrier and the output sun (ω_out = R_o·ω_c). So: underdrive ≥ 2 holds the
    input (tie-up); overdrive ≥ 2 holds the carrier and the output, which ties up the input
    if the underdrive has one element, and leaves only the output held if it has none; one
    in each is a drive; otherwise the output speed is open (neutral).
    """
    u = [e for e in engaged if e in UNDER]
    o = [e for e in engaged if e in OVER]
    if len(u) >= 2 or (len(u) == 1 and len(o) >= 2):
        return "tie-up"
    if len(u) == 0 and len(o) >= 2:
        return "output-held"
    if len(u) == 1 and len(o) == 1:
        return "drive"
    return "neutral"


def test_ev_mst_drives_are_one_element_per_train(ev):
    _, results = ev
    drives = {frozenset(r.engaged): r for r in results if r.is_drive}
    expected = {frozenset((u, o)): UNDER[u] / OVER[o] for u in UNDER for o in OVER}
    assert set(drives) == set(expected)
    for state, ratio in expected.items():
        r = drives[state]
        assert r.ratio == pytest.approx(ratio, rel=1e-12)
        assert r.ratio_exact is None  # radii, no tooth counts
        assert r.dof == 1 and not r.indeterminate and r.idle == ()
        assert r.speeds["su1"] == pytest.approx(1.0)
        assert r.speeds["so2"] == pytest.approx(1 / ratio, rel=1e-12)


def test_ev_mst_gear_one_and_top_values(ev):
    """Spot values: lowest gear R1 = 3.996 (C_co + C_ru1), highest 1/R1 (C_cu + C_ro1)."""
    states = by_state(ev[1])
    assert states[frozenset({"C_co", "C_ru1"})].ratio == pytest.approx(1 + 0.0716 / 0.0239)
    assert states[frozenset({"C_cu", "C_ro1"})].ratio == pytest.approx(0.0239 / 0.0955)
    assert states[frozenset({"C_ru2", "C_ro2"})].ratio == pytest.approx(1.0)


def test_ev_mst_classes_of_all_64_states(ev):
    _, results = ev
    assert len(results) == 64
    got = {frozenset(r.engaged): r.kind for r in results}
    assert len(got) == 64
    for state, kind in got.items():
        assert kind == ev_rule(state), sorted(state)
    counts = {k: list(got.values()).count(k) for k in ("drive", "neutral", "tie-up", "output-held")}
    assert counts == {"drive": 9, "neutral": 7, "tie-up": 44, "output-held": 4}


@pytest.mark.parametrize(
    "engaged, kind",
    [
        ((), "neutral"),
        (("C_ru1",), "neutral"),  # carrier fixed, output sun open
        (("C_ro1",), "neutral"),  # carrier open
        (("C_ru1", "C_ru2"), "tie-up"),  # two rings of one train
        (("C_cu", "C_ru1"), "tie-up"),  # ratio 1 and ratio R1 at once
        (("C_ro1", "C_ro2"), "output-held"),  # overdrive locked, underdrive free
        (("C_ru1", "C_ro1", "C_ro2"), "tie-up"),
    ],
)
def test_ev_mst_named_states(ev, engaged, kind):
    g, _ = ev
    assert analyse_state(rigid_model(g), engaged).kind == kind


def test_ev_mst_slip_of_open_ring_brake(ev):
    """C_co + C_ru1: the open brake C_ru2 slips at ω_ru2 from the Willis equation of u2.

    Set u2 has its sun at the input speed 1 (sun shaft) and its carrier at the underdrive
    carrier speed 1/R1; r_s2(ω_s − ω_c) + r_r2(ω_r − ω_c) = 0 gives ω_r.
    """
    g, _ = ev
    r = analyse_state(rigid_model(g), ["C_co", "C_ru1"])
    w_c = 1 / R_SET1
    w_ru2 = w_c - (RS2 / RR2) * (1 - w_c)
    assert r.slips["C_ru2"] == pytest.approx(w_ru2, rel=1e-12)
    assert r.speeds["ru2"] == pytest.approx(w_ru2, rel=1e-12)
    # the other open elements: carrier clutch C_cu (cu2 − su2) and the two overdrive ring
    # brakes (overdrive locked by C_co: everything at the carrier speed)
    assert r.slips["C_cu"] == pytest.approx(w_c - 1, rel=1e-12)
    assert r.slips["C_ro1"] == pytest.approx(w_c, rel=1e-12)
    assert r.slips["C_ro2"] == pytest.approx(w_c, rel=1e-12)
    assert set(r.slips) == {"C_cu", "C_ru2", "C_ro1", "C_ro2"}
    # the held ring and the planet of u1: r_s(ω_s − ω_c) + r_p(ω_p − ω_c) = 0
    assert r.speeds["ru1"] == 0.0
    rp1 = 0.0239
    assert r.speeds["pu1"] == pytest.approx(w_c - (RS1 / rp1) * (1 - w_c), rel=1e-12)


# --------------------------------------------------------------------------- 8HP70 and 6HP26

HP8_UNKNOWNS = [f"{m}{k}" for k in range(1, 5) for m in "scr"]
HP8_SETS = [
    simple("s1", "c1", "r1", 48, 96),
    simple("s2", "c2", "r2", 48, 96),
    simple("s3", "c3", "r3", 69, 111),
    simple("s4", "c4", "r4", 23, 85),
]
HP8_LINKS = [same("s1", "s2"), same("c1", "r4"), same("r2", "s3"), same("r3", "s4")]
HP8_ELEMENTS = {
    "A": held("s1"),
    "B": held("r1"),
    "C": same("c2", "s4"),
    "D": same("c3", "c4"),
    "E": same("s3", "r3"),
}
HP8_GEARS = [
    ("1", "ABC", 4.696),
    ("2", "ABE", 3.130),
    ("3", "BCE", 2.104),
    ("4", "BDE", 1.667),
    ("5", "BCD", 1.285),
    ("6", "CDE", 1.000),
    ("7", "ACD", 0.839),
    ("8", "ADE", 0.667),
]
HP8_REVERSE = [("R1", "ABD", -3.297)]

HP6_UNKNOWNS = ["s1", "c1", "r1", "ss", "sl", "cr", "rr"]
HP6_SETS = [
    held("s1"),  # sun 1 is part of the housing
    simple("s1", "c1", "r1", 37, 71),
    double("ss", "cr", "rr", 31, 85),  # small sun: short + long pinion
    simple("sl", "cr", "rr", 38, 85),  # large sun: long pinion
]
HP6_ELEMENTS = {
    "A": same("c1", "ss"),
    "B": same("c1", "sl"),
    "E": same("r1", "cr"),
    "C": held("sl"),
    "D": held("cr"),
}
HP6_GEARS = [
    ("1", "AD", 4.171),
    ("2", "AC", 2.340),
    ("3", "AB", 1.521),
    ("4", "AE", 1.143),
    ("5", "BE", 0.867),
    ("6", "CE", 0.691),
]
HP6_REVERSE = [("R1", "BD", -3.403)]


def hp8_model(engaged):
    eqs = HP8_SETS + HP8_LINKS + [HP8_ELEMENTS[e] for e in engaged]
    return classify(eqs, HP8_UNKNOWNS, "c2", "c4")


def hp6_model(engaged):
    eqs = HP6_SETS + [HP6_ELEMENTS[e] for e in engaged]
    return classify(eqs, HP6_UNKNOWNS, "r1", "rr")


def test_hand_closed_forms_agree_with_the_willis_model():
    """A few gears solved fully by hand, to anchor the Fraction model used below.

    8HP gear 1 (ABC): A, B hold sun 1 and ring 1, so carrier 1 = ring 4 stands; C puts
    sun 4 at the input: 23·1 + 85·0 = 108·ω_c4, ratio 108/23. Gear 8 (ADE): E locks set 3
    (s3 = r3 = c3), D ties c3 to c4, so r2 = s4 = c4 = x and c1 = r4; set 2 (s2 = 0, c2 = 1):
    96x = 144, x = 3/2, ratio 2/3. 6HP gear 1 (AD): ω_c1 = 71/108 (ring in, sun fixed) into
    the small sun, Ravigneaux carrier held: 31·71/108 = 85·ω_rr, ratio 9180/2201. 6HP gear 6
    (CE): large sun held, carrier at input: 85·ω_rr = 123, ratio 85/123. Reverse (BD):
    38·71/108 + 85·ω_rr = 0, ratio −4590/1349.
    """
    assert hp8_model("ABC") == ("drive", F(108, 23))
    assert hp8_model("ADE") == ("drive", F(2, 3))
    assert hp8_model("CDE") == ("drive", F(1))
    assert hp6_model("AD") == ("drive", F(108 * 85, 31 * 71))
    assert hp6_model("CE") == ("drive", F(85, 123))
    assert hp6_model("BD") == ("drive", -F(85 * 108, 38 * 71))
    assert hp6_model("AB") == ("drive", F(108, 71))


@pytest.mark.parametrize(
    "fixture, model, gears, reverse",
    [
        ("hp8", hp8_model, HP8_GEARS, HP8_REVERSE),
        ("hp6", hp6_model, HP6_GEARS, HP6_REVERSE),
    ],
)
def test_published_gears(request, fixture, model, gears, reverse):
    """Published ratios to 3 decimals, in the published gear order, exact where teeth given."""
    _, results = request.getfixturevalue(fixture)
    states = by_state(results)
    for _, elements, published in gears + reverse:
        r = states[frozenset(elements)]
        assert r.kind == "drive", elements
        assert round(r.ratio, 3) == pytest.approx(published, abs=1e-12), elements
        kind, exact = model(elements)
        assert kind == "drive"
        assert r.ratio_exact == exact, elements
        assert r.ratio == pytest.approx(float(exact), rel=1e-12)
        assert not r.indeterminate and r.dof == 1 and r.idle == ()

    table = gear_table(results)
    assert [g.name for g in table.forward] == [name for name, _, _ in gears]
    assert [g.name for g in table.reverse] == [name for name, _, _ in reverse]
    for gear, (name, elements, published) in zip([*table.forward, *table.reverse], gears + reverse):
        assert gear.name == name
        assert [frozenset(s) for s in gear.states] == [frozenset(elements)]
        assert round(gear.ratio, 3) == pytest.approx(published, abs=1e-12)
        assert gear.ratio_exact == model(elements)[1]
    fwd = [g.ratio for g in table.forward]
    assert fwd == sorted(fwd, reverse=True) and fwd[-1] > 0
    assert all(g.ratio < 0 for g in table.reverse)
    assert table.forward[0].step is None
    for prev, gear in zip(table.forward, table.forward[1:]):
        assert gear.step == pytest.approx(prev.ratio / gear.ratio)
    assert table.spread == pytest.approx(fwd[0] / fwd[-1])


def test_8hp_gear_one_is_108_over_23(hp8):
    table = gear_table(hp8[1])
    assert table.forward[0].ratio_exact == F(108, 23)
    assert table.reverse[0].ratio_exact == F(-1744, 529)  # −3.297: 1744/529 = 3.2968…


@pytest.mark.parametrize(
    "fixture, model",
    [("hp8", hp8_model), ("hp6", hp6_model)],
)
def test_every_state_against_the_willis_model(request, fixture, model):
    """All 32 states of each real transmission classified by the hand-written model."""
    _, results = request.getfixturevalue(fixture)
    assert len(results) == 32
    for r in results:
        kind, exact = model(r.engaged)
        assert r.kind == kind, r.engaged
        if kind == "drive":
            assert r.ratio_exact == exact


@pytest.mark.parametrize(
    "fixture, engaged, kind",
    [
        # a single element leaves three (8HP) or two (6HP) free motions: the output is open
        *[("hp8", (e,), "neutral") for e in "ABCDE"],
        *[("hp6", (e,), "neutral") for e in "ABCDE"],
        ("hp8", (), "neutral"),
        # ABC already fixes every speed (gear 1: c3 = 143/120 but c4 = 23/108); D would
        # make them equal, so only ω_in = 0 is left
        ("hp8", tuple("ABCD"), "tie-up"),
        # A: s2 = 0; C and E: r2 = s3 = r3 = s4 = c2; set 2 then needs 96·ω = 144·ω
        ("hp8", tuple("ACE"), "tie-up"),
        ("hp8", tuple("ABCDE"), "tie-up"),
        # 6HP: both brakes lock the Ravigneaux set (large sun and carrier held), the front
        # set still turns with the input
        ("hp6", ("C", "D"), "output-held"),
        # B and C hold carrier 1, which holds ring 1 (sun 1 fixed) = the input
        ("hp6", ("B", "C"), "tie-up"),
        ("hp6", ("D", "E"), "tie-up"),  # E joins the input to the held carrier
        ("hp6", tuple("ABE"), "tie-up"),
    ],
)
def test_non_gear_states(request, fixture, engaged, kind):
    g, _ = request.getfixturevalue(fixture)
    assert analyse_state(rigid_model(g), engaged).kind == kind


def test_8hp_gear_one_torques_by_hand(hp8):
    """ABC with unit input torque, traced set by set.

    Set 3's carrier is free (D open), so set 3 carries no torque, hence neither does ring 2
    nor set 2: all input torque goes through C into sun 4 (C's reaction on its first body
    c2 is −1). Set 4: T_s = 1 → T_r4 = 85/23, T_c4 = −108/23 (the load). Ring 4 = carrier 1
    receives 85/23 from set 1, so set 1 has T_c1 = −85/23 = −144μ: T_s1 = 48μ = 85/69
    (brake A) and T_r1 = 96μ = 170/69 (brake B).
    """
    g, _ = hp8
    r = analyse_state(rigid_model(g), "ABC")
    assert r.output_torque == pytest.approx(108 / 23, rel=1e-10)
    assert r.reactions["A"] == pytest.approx(85 / 69, rel=1e-10)
    assert r.reactions["B"] == pytest.approx(170 / 69, rel=1e-10)
    assert r.reactions["C"] == pytest.approx(-1.0, rel=1e-10)
    assert r.housing_torque == pytest.approx(-255 / 69, rel=1e-10)
    for mesh in ("RS2.sun_planet", "RS2.ring_planet", "RS3.sun_planet", "RS3.ring_planet"):
        assert r.mesh_forces[mesh] == pytest.approx(0.0, abs=1e-8)
    # set 4's sun takes the unit torque: F_sp = 1 / r_s4 (base radius)
    r_s4 = base_radius(0.0018, 23)
    assert MESH_SIGN * r.mesh_forces["RS4.sun_planet"] == pytest.approx(1 / r_s4, rel=1e-10)


def test_6hp_gear_one_torques_by_hand(hp6):
    """AD with unit input torque on ring 1.

    Front set (sun fixed): T_r = 1 → T_s1 = 37/71 from the housing link, T_c1 = −108/71
    from clutch A (its reaction on c1). The small sun gets 108/71; Ravigneaux with the
    carrier held, small-sun Willis coefficients (31, −85, 54): T = μ·(31, −85, 54),
    μ = 108/(71·31): load −85μ (output torque 9180/2201), brake D 54μ = 5832/2201. The
    housing receives −(5832/2201 + 37/71) = −6979/2201 = 1 − 9180/2201.
    """
    g, _ = hp6
    r = analyse_state(rigid_model(g), "AD")
    assert r.output_torque == pytest.approx(9180 / 2201, rel=1e-10)
    assert r.reactions["A"] == pytest.approx(-108 / 71, rel=1e-10)
    assert r.reactions["D"] == pytest.approx(5832 / 2201, rel=1e-10)
    assert r.housing_torque == pytest.approx(-6979 / 2201, rel=1e-10)
    assert r.mesh_forces["ravigneaux.sun_long"] == pytest.approx(0.0, abs=1e-8)


# --------------------------------------------------------------------------- torque balance

EV_GEOMETRY = {  # set -> (type, role -> body, carrier, role -> base radius)
    s: (
        "simple",
        {"sun": f"s{s}", "planet": f"p{s}", "ring": f"r{s}"},
        f"c{s}",
        {"sun": rs, "planet": rp, "ring": rr},
    )
    for s, (rs, rp, rr) in {
        "u1": (0.0239, 0.0239, 0.0716),
        "u2": (0.0358, 0.0119, 0.0597),
        "o1": (0.0239, 0.0239, 0.0716),
        "o2": (0.0358, 0.0119, 0.0597),
    }.items()
}


def _teeth_geometry(module, sets):
    out = {}
    for sid, (kind, members, carrier, teeth) in sets.items():
        radii = {role: base_radius(module, z) for role, z in teeth.items()}
        out[sid] = (kind, members, carrier, radii)
    return out


HP8_GEOMETRY = _teeth_geometry(
    0.0018,
    {
        f"RS{k}": (
            "simple",
            {"sun": f"s{k}", "planet": f"p{k}", "ring": f"r{k}"},
            f"c{k}",
            {"sun": zs, "planet": zp, "ring": zr},
        )
        for k, (zs, zp, zr) in enumerate(
            [(48, 24, 96), (48, 24, 96), (69, 21, 111), (23, 31, 85)], 1
        )
    },
)
HP6_GEOMETRY = _teeth_geometry(
    0.0016,
    {
        "front": (
            "simple",
            {"sun": "s1", "planet": "p1", "ring": "r1"},
            "c1",
            {"sun": 37, "planet": 17, "ring": 71},
        ),
        "ravigneaux": (
            "ravigneaux",
            {
                "sun_short": "ss",
                "sun_long": "sl",
                "planet_short": "ps",
                "planet_long": "pl",
                "ring": "rr",
            },
            "cr",
            {"sun_short": 31, "sun_long": 38, "planet_short": 21, "planet_long": 23, "ring": 85},
        ),
    },
)

# typed from the YAML files: links (as groups of bodies one rigid piece), shafts, clutches,
# brakes, input, output
TRANSMISSIONS = {
    "ev-mst": dict(
        geometry=EV_GEOMETRY,
        rigid=[],
        ground=[],
        shafts={
            "k_su": ("su1", "su2"),
            "k_pcu": ("cu1", "cu2"),
            "k_pc": ("cu2", "co1"),
            "k_so": ("so1", "so2"),
            "k_pco": ("co1", "co2"),
        },
        clutches={"C_cu": ("cu2", "su2"), "C_co": ("co1", "so1")},
        brakes={"C_ru1": "ru1", "C_ru2": "ru2", "C_ro1": "ro1", "C_ro2": "ro2"},
        input="su1",
        output="so2",
    ),
    "configs/zf_8hp70.yaml": dict(
        geometry=HP8_GEOMETRY,
        rigid=[("s1", "s2"), ("c1", "r4"), ("r2", "s3"), ("r3", "s4")],
        ground=[],
        shafts={},
        clutches={"C": ("c2", "s4"), "D": ("c3", "c4"), "E": ("s3", "r3")},
        brakes={"A": "s1", "B": "r1"},
        input="c2",
        output="c4",
    ),
    "configs/zf_6hp26.yaml": dict(
        geometry=HP6_GEOMETRY,
        rigid=[],
        ground=["s1"],
        shafts={},
        clutches={"A": ("c1", "ss"), "B": ("c1", "sl"), "E": ("r1", "cr")},
        brakes={"C": "sl", "D": "cr"},
        input="r1",
        output="rr",
    ),
}


def body_torques(spec, r):
    """Torque on every body from meshes, shafts, engaged elements and input/output."""
    tq: dict[str, float] = {}

    def add(body, value):
        tq[body] = tq.get(body, 0.0) + value

    for sid, (kind, members, carrier, radii) in spec["geometry"].items():
        for name, (ra_role, rb_role, sign) in LAYOUT[kind].items():
            f = MESH_SIGN * r.mesh_forces[f"{sid}.{name}"]  # compressive force
            ra, rb = radii[ra_role], radii[rb_role]
            add(members[ra_role], -f * ra)
            add(members[rb_role], -f * sign * rb)
            add(carrier, f * (ra + sign * rb))
    for sid, (a, b) in spec["shafts"].items():
        q = SHAFT_SIGN * r.shaft_torques[sid]  # k·(θ_a − θ_b)
        add(a, -q)
        add(b, q)
    for cid, (a, b) in spec["clutches"].items():
        if cid in r.engaged:
            add(a, r.reactions[cid])
            add(b, -r.reactions[cid])
    for bid, body in spec["brakes"].items():
        if bid in r.engaged:
            add(body, r.reactions[bid])
    add(spec["input"], 1.0)
    add(spec["output"], -r.output_torque)
    return tq


ALL_DRIVES = [
    (name, state)
    for name in TRANSMISSIONS
    for state in [
        r.engaged
        for r in analyse_all(structure.build_graph(pt.load(name).transmission))
        if r.kind == "drive"
    ]
]


EV_ELEMENT_IDS = ["C_cu", "C_co", "C_ru1", "C_ru2", "C_ro1", "C_ro2"]  # file order


def test_the_balance_check_covers_every_drive():
    """ALL_DRIVES (the parametrization below) holds exactly the drives the hand-written models
    give, so no transmission's drives can drop out of the balance check unnoticed."""
    got = {name: {frozenset(s) for n, s in ALL_DRIVES if n == name} for name in TRANSMISSIONS}
    subsets = [
        frozenset(c)
        for k in range(len(EV_ELEMENT_IDS) + 1)
        for c in itertools.combinations(EV_ELEMENT_IDS, k)
    ]
    assert got["ev-mst"] == {s for s in subsets if ev_rule(s) == "drive"}
    for name, model in (("configs/zf_8hp70.yaml", hp8_model), ("configs/zf_6hp26.yaml", hp6_model)):
        states = [frozenset(c) for k in range(6) for c in itertools.combinations("ABCDE", k)]
        assert got[name] == {s for s in states if model(sorted(s))[0] == "drive"}, name
    assert len(got["ev-mst"]) == 9


@pytest.fixture(scope="module")
def models():
    return {
        name: rigid_model(structure.build_graph(pt.load(name).transmission))
        for name in TRANSMISSIONS
    }


@pytest.mark.parametrize(
    "name, engaged", ALL_DRIVES, ids=[f"{n.split('/')[-1]}:{'+'.join(s)}" for n, s in ALL_DRIVES]
)
def test_torque_and_power_balance(models, name, engaged):
    spec = TRANSMISSIONS[name]
    r = analyse_state(models[name], engaged)
    assert r.kind == "drive"
    brakes = sum(r.reactions[b] for b in spec["brakes"] if b in r.engaged)
    assert set(r.reactions) == set(r.engaged)

    # lossless: output torque = ratio; power in (1·1) = power out (T_out·ω_out)
    assert r.output_torque == pytest.approx(r.ratio, rel=1e-9)
    assert 1.0 * 1.0 + (-r.output_torque) * (1 / r.ratio) == pytest.approx(0.0, abs=1e-9)

    # the whole transmission: input + load + everything the housing applies = 0, and the
    # housing receives the opposite. Without ground links the housing is reached through
    # the brakes only (no fixed-axis gear pairs here), so housing = −Σ brake reactions.
    assert 1.0 - r.output_torque - r.housing_torque == pytest.approx(0.0, abs=1e-9)
    if not spec["ground"]:
        assert r.housing_torque == pytest.approx(-brakes, abs=1e-9)
        assert 1.0 - r.output_torque + brakes == pytest.approx(0.0, abs=1e-9)

    # each rigid piece (bodies joined by links) is in equilibrium; a piece tied to the
    # housing by a link takes an unreported link torque, so it gives the link torque instead
    tq = body_torques(spec, r)
    pieces = [set(p) for p in spec["rigid"]]
    linked = {b for p in pieces for b in p}
    pieces += [{b} for b in tq if b not in linked]
    ground_link = 0.0
    for piece in pieces:
        total = sum(tq[b] for b in piece)  # every body of a set takes mesh forces
        if piece & set(spec["ground"]):
            ground_link += -total  # torque the housing link applies to the piece
        else:
            assert total == pytest.approx(0.0, abs=1e-8), sorted(piece)
    assert r.housing_torque == pytest.approx(-(brakes + ground_link), abs=1e-8)

    # power: Σ over bodies of external torque × speed (brakes and ground links at speed 0)
    external = {spec["input"]: 1.0, spec["output"]: -r.output_torque}
    for b, body in spec["brakes"].items():
        if b in r.engaged:
            external[body] = external.get(body, 0.0) + r.reactions[b]
    assert sum(t * r.speeds[b] for b, t in external.items()) == pytest.approx(0.0, abs=1e-9)
    # and every mesh, shaft and clutch is workless: Σ (all torques on a body) × speed = 0
    assert sum(t * r.speeds[b] for b, t in tq.items()) == pytest.approx(0.0, abs=1e-8)


# --------------------------------------------------------------------------- single sets

ZS, ZP, ZR = 30, 21, 72
MODULE = 0.002


def simple_data(inp, out, brakes=(), clutches=()):
    """One simple set s/p/c/r (sun 30, planet 21, ring 72, module 2 mm; meshes of 3e8 N/m
    and 500 N·s/m), brakes B_<body>, clutches K_<a><b>."""
    return examples.simple_set(
        inp,
        out,
        brakes=brakes,
        clutches=clutches,
        teeth={"sun": ZS, "planet": ZP, "ring": ZR},
        module=MODULE,
        sun_planet={"stiffness": 3.0e8, "damping": 500.0},
    )


def one_state(source, engaged=None):
    """The rigid analysis of one state of YAML text or a builder's data (all its elements
    engaged unless given)."""
    t = (
        pt.loads(source) if isinstance(source, str) else pt.Drivetrain.from_dict(source)
    ).transmission
    g = structure.build_graph(t)
    return analyse_state(rigid_model(g), t.element_ids if engaged is None else engaged)


Zs, Zr = F(ZS), F(ZR)
SIMPLE_CASES = [
    # (input, output, held, ratio from Zs ω_s + Zr ω_r = (Zs + Zr) ω_c)
    ("s", "c", "r", 1 + Zr / Zs),
    ("c", "s", "r", 1 / (1 + Zr / Zs)),
    ("r", "c", "s", 1 + Zs / Zr),
    ("c", "r", "s", 1 / (1 + Zs / Zr)),
    ("s", "r", "c", -Zr / Zs),
    ("r", "s", "c", -Zs / Zr),
]


@pytest.mark.parametrize("inp, out, hold, ratio", SIMPLE_CASES)
def test_willis_simple_set(inp, out, hold, ratio):
    r = one_state(simple_data(inp, out, brakes=[hold]))
    assert r.kind == "drive"
    assert r.ratio_exact == ratio
    assert r.ratio == pytest.approx(float(ratio), rel=1e-12)
    assert r.output_torque == pytest.approx(float(ratio), rel=1e-10)
    assert r.speeds[hold] == 0.0
    # the planet: Z_s(ω_s − ω_c) + Z_p(ω_p − ω_c) = 0
    w = r.speeds
    assert ZS * (w["s"] - w["c"]) + ZP * (w["p"] - w["c"]) == pytest.approx(0.0, abs=1e-12)


def test_simple_set_open_is_neutral_and_all_held_ties_up():
    assert one_state(simple_data("s", "c", brakes=["r"]), []).kind == "neutral"
    assert one_state(simple_data("s", "c", brakes=["r", "c"])).kind == "tie-up"
    assert one_state(simple_data("s", "c", brakes=["c"])).kind == "output-held"


def test_simple_set_reaction_and_mesh_forces():
    """Sun in (unit torque), ring held, carrier out.

    Virtual work with Z_s δs + Z_r δr = (Z_s + Z_r) δc: T = μ(Z_s, Z_r, −(Z_s + Z_r)), T_s = 1.
    The brake applies +Z_r/Z_s to the ring (the housing receives −Z_r/Z_s), the carrier
    delivers (1 + Z_r/Z_s). Both meshes carry the total tangential force T_in / r_s, with
    base radius r_s = m·z·cos 20°/2 (ring: (Z_r/Z_s) / r_r = 1/r_s as r_r/r_s = Z_r/Z_s).
    """
    r = one_state(simple_data("s", "c", brakes=["r"]))
    assert r.reactions["B_r"] == pytest.approx(ZR / ZS, rel=1e-10)
    assert r.housing_torque == pytest.approx(-ZR / ZS, rel=1e-10)
    assert r.output_torque == pytest.approx(1 + ZR / ZS, rel=1e-10)
    r_s = MODULE * ZS * math.cos(math.radians(20)) / 2
    assert abs(r.mesh_forces["S.sun_planet"]) == pytest.approx(1 / r_s, rel=1e-10)
    assert MESH_SIGN * r.mesh_forces["S.sun_planet"] == pytest.approx(1 / r_s, rel=1e-10)
    assert MESH_SIGN * r.mesh_forces["S.ring_planet"] == pytest.approx(1 / r_s, rel=1e-10)
    assert not r.indeterminate and r.redundancy == 0


def test_redundant_consistent_clutches():
    """Sun–carrier and carrier–ring clutches: either one locks the set; both are redundant."""
    both = one_state(simple_data("s", "r", clutches=[("s", "c"), ("c", "r")]))
    assert both.kind == "drive"
    assert both.ratio == pytest.approx(1.0) and both.ratio_exact == 1
    assert both.indeterminate and both.redundancy == 1
    assert both.output_torque == pytest.approx(1.0)
    assert both.housing_torque == pytest.approx(0.0, abs=1e-12)
    for clutch in ("K_sc", "K_cr"):
        one = one_state(simple_data("s", "r", clutches=[("s", "c"), ("c", "r")]), [clutch])
        assert one.kind == "drive" and one.ratio_exact == 1
        assert not one.indeterminate and one.redundancy == 0
        assert one.output_torque == pytest.approx(1.0)
    # the gear table keeps only the determinate ones
    t = pt.Drivetrain.from_dict(
        simple_data("s", "r", clutches=[("s", "c"), ("c", "r")])
    ).transmission
    table = gear_table(analyse_all(structure.build_graph(t)))
    assert [g.name for g in table.forward] == ["1"]
    assert {frozenset(s) for s in table.forward[0].states} == {
        frozenset({"K_sc"}),
        frozenset({"K_cr"}),
    }


IDLE_YAML = f"""
title: a driving set and a second set hung on the input sun
input: s
output: c
bodies:
  - {{id: s, kind: sun, inertia: 1.0e-4}}
  - {{id: p, kind: planet, inertia: 2.0e-5}}
  - {{id: c, kind: carrier, inertia: 3.0e-3}}
  - {{id: r, kind: ring, inertia: 1.2e-2}}
  - {{id: s2, kind: sun, inertia: 1.0e-4}}
  - {{id: p2, kind: planet, inertia: 2.0e-5}}
  - {{id: c2, kind: carrier, inertia: 3.0e-3}}
  - {{id: r2, kind: ring, inertia: 1.2e-2}}
  - {{id: x, kind: shaft, inertia: 1.0e-3, note: joined to nothing but c2 through K}}
mesh_defaults: {{stiffness: 3.0e8}}
planetary_sets:
  - {{id: S, carrier: c, members: {{sun: s, planet: p, ring: r}}, planets: 3,
     teeth: {{sun: {ZS}, planet: {ZP}, ring: {ZR}}}, module: {MODULE}}}
  - {{id: S2, carrier: c2, members: {{sun: s2, planet: p2, ring: r2}}, planets: 3,
     teeth: {{sun: {ZS}, planet: {ZP}, ring: {ZR}}}, module: {MODULE}}}
links:
  - {{id: L, between: [s, s2]}}
clutches:
  - {{id: K, between: [x, c2]}}
brakes:
  - {{id: B_r, body: r}}
  - {{id: B_r2, body: r2}}
"""


def test_idle_members():
    """Set S2's sun turns with the input, but its carrier and ring are free (one motion),
    and x hangs on c2 through the open clutch K (another): idle, speeds None; still a drive."""
    r = one_state(IDLE_YAML, ["B_r"])
    assert r.kind == "drive" and r.dof == 3
    assert r.ratio_exact == 1 + Zr / Zs
    assert set(r.idle) == {"p2", "c2", "r2", "x"}
    for body in r.idle:
        assert r.speeds[body] is None
    assert r.speeds["s2"] == pytest.approx(1.0)
    assert r.slips == {"K": None, "B_r2": None}
    assert r.output_torque == pytest.approx(1 + ZR / ZS, rel=1e-10)
    assert r.mesh_forces["S2.sun_planet"] == pytest.approx(0.0, abs=1e-8)
    assert r.mesh_forces["S2.ring_planet"] == pytest.approx(0.0, abs=1e-8)
    assert not r.indeterminate

    # holding r2 fixes S2 (ω_c2 = 1/(1 + Zr/Zs)); only x stays idle, and K slips at −ω_c2
    r = one_state(IDLE_YAML, ["B_r", "B_r2"])
    assert r.kind == "drive" and r.dof == 2 and r.idle == ("x",)
    assert r.speeds["c2"] == pytest.approx(float(1 / (1 + Zr / Zs)), rel=1e-12)
    assert r.slips["K"] is None
    # engaging K takes x along: nothing idle
    r = one_state(IDLE_YAML, ["B_r", "B_r2", "K"])
    assert r.kind == "drive" and r.dof == 1 and r.idle == ()
    assert r.speeds["x"] == pytest.approx(float(1 / (1 + Zr / Zs)), rel=1e-12)
    assert not r.indeterminate


def double_yaml(inp, out, hold):
    return f"""
title: one double-pinion set
input: {inp}
output: {out}
bodies:
  - {{id: s, kind: sun, inertia: 1.0e-4}}
  - {{id: pi, kind: planet, inertia: 2.0e-5}}
  - {{id: po, kind: planet, inertia: 2.0e-5}}
  - {{id: c, kind: carrier, inertia: 3.0e-3}}
  - {{id: r, kind: ring, inertia: 1.2e-2}}
mesh_defaults: {{stiffness: 3.0e8}}
planetary_sets:
  - id: D
    type: double-pinion
    carrier: c
    members: {{sun: s, planet_inner: pi, planet_outer: po, ring: r}}
    planets: 3
    teeth: {{sun: 30, planet_inner: 15, planet_outer: 17, ring: 80}}
    module: 0.002
brakes:
  - {{id: B, body: {hold}}}
"""


DZs, DZr = F(30), F(80)
DOUBLE_CASES = [
    # Zs ω_s − Zr ω_r = (Zs − Zr) ω_c
    ("s", "r", "c", DZr / DZs),  # +8/3: the extra planet flips the sign
    ("r", "s", "c", DZs / DZr),
    ("s", "c", "r", 1 - DZr / DZs),  # −5/3
    ("c", "s", "r", 1 / (1 - DZr / DZs)),
    ("r", "c", "s", 1 - DZs / DZr),  # 5/8
    ("c", "r", "s", 1 / (1 - DZs / DZr)),
]


@pytest.mark.parametrize("inp, out, hold, ratio", DOUBLE_CASES)
def test_willis_double_pinion(inp, out, hold, ratio):
    r = one_state(double_yaml(inp, out, hold))
    assert r.kind == "drive"
    assert r.ratio_exact == ratio
    assert r.ratio == pytest.approx(float(ratio), rel=1e-12)
    assert r.output_torque == pytest.approx(float(ratio), rel=1e-10)


RAV_T = {"ss": 30, "sl": 36, "ps": 18, "pl": 21, "r": 78}  # 36 + 2·21 = 78


def ravigneaux_yaml(inp, out):
    return f"""
title: one Ravigneaux set
input: {inp}
output: {out}
bodies:
  - {{id: ss, kind: sun, inertia: 1.0e-4}}
  - {{id: sl, kind: sun, inertia: 1.0e-4}}
  - {{id: ps, kind: planet, inertia: 2.0e-5}}
  - {{id: pl, kind: planet, inertia: 2.0e-5}}
  - {{id: c, kind: carrier, inertia: 3.0e-3}}
  - {{id: r, kind: ring, inertia: 1.2e-2}}
mesh_defaults: {{stiffness: 3.0e8}}
planetary_sets:
  - id: RV
    type: ravigneaux
    carrier: c
    members: {{sun_short: ss, sun_long: sl, planet_short: ps, planet_long: pl, ring: r}}
    planets: 3
    teeth: {{sun_short: {RAV_T["ss"]}, sun_long: {RAV_T["sl"]}, planet_short: {RAV_T["ps"]},
             planet_long: {RAV_T["pl"]}, ring: {RAV_T["r"]}}}
    module: 0.002
brakes:
  - {{id: B_ss, body: ss}}
  - {{id: B_sl, body: sl}}
  - {{id: B_c, body: c}}
  - {{id: B_r, body: r}}
"""


Zss, Zsl, Zrr = F(RAV_T["ss"]), F(RAV_T["sl"]), F(RAV_T["r"])
RAV_CASES = [
    # small sun:  Zss ω_ss − Zr ω_r = (Zss − Zr) ω_c   (short + long pinion: + sign)
    # large sun:  Zsl ω_sl + Zr ω_r = (Zsl + Zr) ω_c   (long pinion: − sign)
    ("ss", "r", ["B_c"], Zrr / Zss),
    ("sl", "r", ["B_c"], -Zrr / Zsl),
    ("ss", "c", ["B_r"], 1 - Zrr / Zss),
    ("sl", "c", ["B_r"], 1 + Zrr / Zsl),
    ("r", "ss", ["B_c"], Zss / Zrr),
    ("r", "sl", ["B_c"], -Zsl / Zrr),
    # both at once: large sun held, small sun in, ring out (the 6HP's second gear):
    # ω_c = Zr ω_r/(Zsl + Zr), Zss ω_ss = Zr ω_r (Zsl + Zss)/(Zsl + Zr)
    ("ss", "r", ["B_sl"], Zrr * (Zsl + Zss) / (Zss * (Zsl + Zrr))),
    # small sun held, large sun in, ring out: ω_c = −Zr ω_r/(Zss − Zr) from the small sun,
    # then Zsl ω_sl = (Zsl + Zr) ω_c − Zr ω_r
    ("sl", "r", ["B_ss"], ((Zsl + Zrr) * Zrr / (Zrr - Zss) - Zrr) / Zsl),
]


@pytest.mark.parametrize("inp, out, engaged, ratio", RAV_CASES)
def test_willis_ravigneaux(inp, out, engaged, ratio):
    r = one_state(ravigneaux_yaml(inp, out), engaged)
    assert r.kind == "drive"
    assert r.ratio_exact == ratio
    assert r.ratio == pytest.approx(float(ratio), rel=1e-12)
    w = r.speeds
    assert Zss * w["ss"] - Zrr * w["r"] - (Zss - Zrr) * w["c"] == pytest.approx(0, abs=1e-12)
    assert Zsl * w["sl"] + Zrr * w["r"] - (Zsl + Zrr) * w["c"] == pytest.approx(0, abs=1e-12)


def test_ravigneaux_two_held_members_lock_it():
    """Two of sl, c, r held: one Willis equation holds the third, the other the small sun."""
    assert one_state(ravigneaux_yaml("ss", "r"), ["B_sl", "B_c"]).kind == "tie-up"
    assert one_state(ravigneaux_yaml("ss", "r"), ["B_sl", "B_r"]).kind == "tie-up"
    assert one_state(ravigneaux_yaml("ss", "r"), []).kind == "neutral"


# ------------------------------------------------------------ signs and ground links


def test_rigid_forces_are_the_stiff_limit_of_the_elastic_model():
    """The rigid view should report the forces the elastic model carries under the same load.

    ev-mst, C_co + C_ru1, unit torque on the input with the output held: K·θ = e_in over
    the reduced coordinates minus the output's. The elastic model's mesh force is n·k·δ with
    δ = R·θ (positive = compression, K = Rᵀ diag(n·k) R) and its shaft torque k·(θ_a − θ_b).
    The driven u1 sun–planet mesh is compressed (+1/r_s = +41.84 N), and the carrier and
    sun segments carry +R1 N·m from the underdrive to the output; plantrain reports both
    with the same sign.
    """
    g = structure.build_graph(pt.load("ev-mst").transmission)
    state = ["C_co", "C_ru1"]
    r = analyse_state(rigid_model(g), state)
    full = structure.assemble(g)
    red = structure.reduced_system(g, state)
    o = next(k for k, grp in enumerate(red.groups) if "so2" in grp)
    i = next(k for k, grp in enumerate(red.groups) if "su1" in grp)
    keep = [k for k in range(len(red.coordinates)) if k != o]
    rhs = np.zeros(len(red.coordinates))
    rhs[i] = 1.0
    theta = np.zeros(len(red.coordinates))
    theta[keep] = np.linalg.solve(red.K[np.ix_(keep, keep)], rhs[keep])
    theta_full = red.T @ theta
    mesh = dict(zip(full.mesh_ids, full.mesh_stiffness * (full.R @ theta_full)))
    shaft = dict(zip(full.shaft_ids, full.shaft_stiffness * (full.D @ theta_full)))
    assert mesh["u1.sun_planet"] == pytest.approx(1 / 0.0239, rel=1e-6)  # the reference
    for mid, f in mesh.items():
        assert r.mesh_forces[mid] == pytest.approx(f, rel=1e-6, abs=1e-6)
    for sid, q in shaft.items():
        assert r.shaft_torques[sid] == pytest.approx(q, rel=1e-6, abs=1e-6)


def test_ground_link_written_ground_first():
    """The schema accepts `between: [ground, r]` for a link; the rigid view should treat it
    like `[r, ground]` (ring held: sun in, carrier out, 1 + Zr/Zs)."""
    data = simple_data("s", "c") | {"links": [{"id": "L", "between": ["ground", "r"]}]}
    r = one_state(data, [])
    assert r.kind == "drive" and r.ratio_exact == 1 + Zr / Zs
    assert r.output_torque == pytest.approx(1 + ZR / ZS)


def test_ground_link_written_ground_last():
    data = simple_data("s", "c") | {"links": [{"id": "L", "between": ["r", "ground"]}]}
    r = one_state(data, [])
    assert r.kind == "drive" and r.ratio_exact == 1 + Zr / Zs
    assert r.output_torque == pytest.approx(1 + ZR / ZS)
    assert r.housing_torque == pytest.approx(1 - (1 + ZR / ZS))
    assert r.reactions == {}


def test_all_states_order_and_count(ev):
    """analyse_all covers every subset once, by size then file order (each state's engaged
    elements listed sorted)."""
    _, results = ev
    sizes = [len(r.engaged) for r in results]
    assert sizes == sorted(sizes)
    assert len({frozenset(r.engaged) for r in results}) == 64
    expected = [
        tuple(sorted(c)) for k in range(7) for c in itertools.combinations(EV_ELEMENT_IDS, k)
    ]
    assert [r.engaged for r in results] == expected

"""Property-based tests (Hypothesis) over random transmissions.

A strategy builds random but valid transmissions: one to four planetary sets (simple, or now
and then double-pinion) with random tooth counts that fit (ring = sun + 2·planet), joined to
the sets before them by a permanent link, a shaft or a shared member, with extra links, random
clutches between members, brakes holding members, and input and output on two members (or on
shafts springing from them). Each is written as YAML and read with ``plantrain.config.loading.loads``.

The expected rigid view is computed here, not by plantrain: the unknowns are the speeds of
every body (planets too), the equations are written from the generated description alone,

- a mesh of gears a and b on carrier c, counted in teeth, from the speeds of the pitch points
  relative to the carrier: external  z_a(ω_a − ω_c) = −z_b(ω_b − ω_c),
                           internal  z_a(ω_a − ω_c) = +z_b(ω_b − ω_c);
- links, shafts (rigid here) and engaged clutches: ω_a = ω_b; engaged brakes: ω = 0;

and solved in fractions by Gaussian elimination. The textbook cases check the signs first:
carrier held, sun → ring = −z_r/z_s; ring held, sun → carrier = 1 + z_r/z_s.

Classes, as ``docs/kinematics.md`` defines them: tie-up (the input cannot turn), output-held
(the input turns, the output cannot), drive (every motion with the input at rest has the
output at rest, so ω_out = μ·ω_in; ratio = 1/μ), neutral (otherwise). dof = unknowns − rank.

The other properties: the reduced M is positive definite and K, C positive semidefinite, the
modal analysis finds as many rigid-body modes as the rigid view has dof, ``plantrain modal``
never fails internally (on models with extreme inertias, stiffnesses and damping), and short
random simulations stay finite with an energy account that closes to 1e-6 of the energy
moved, with no negative loss.

``PLANTRAIN_PROPERTY_SCALE`` multiplies every test's number of examples (default 1; e.g. 20
for a long search); the examples are derandomized, so one tree and one selection of tests run
the same ones every time (Hypothesis also draws constants from the modules loaded, so this
file run alone sees other examples than the whole suite).
``PLANTRAIN_PROPERTY_SHRINK=1`` shrinks a failing simulation example (off by default: every
try is a whole run, and Hypothesis may spend minutes on it).
"""

from __future__ import annotations

import contextlib
import io
import itertools
import json
import math
import os
import tempfile
from collections import Counter
from dataclasses import dataclass, field
from fractions import Fraction as F
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml
from hypothesis import HealthCheck, Phase, given, note, settings
from hypothesis import strategies as st

from plantrain.analysis.kinematics import analyse_all
from plantrain.analysis.modal import modes
from plantrain.config.loading import loads
from plantrain.config.scenario import load_scenario
from plantrain.dynamics.simulate import simulate
from plantrain.output.cli import main as cli_main
from plantrain.structure.assembly import assemble, reduce
from plantrain.structure.graph import build_graph
from plantrain.structure.topology import merge

GROUND = "ground"
_SCALE = float(os.environ.get("PLANTRAIN_PROPERTY_SCALE", "1"))
_SHRINK_RUNS = os.environ.get("PLANTRAIN_PROPERTY_SHRINK") == "1"


def _settings(n: int, shrink: bool = True) -> settings:
    return settings(
        max_examples=max(1, int(n * _SCALE)),
        # no explain phase: it is slow, and writes patch files into the repository
        phases=[p for p in Phase if p != Phase.explain and (shrink or p != Phase.shrink)],
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        print_blob=True,
    )


# --------------------------------------------------------------------------- exact algebra


def _null_basis(rows: list[list[F]], n: int) -> list[list[F]]:
    """A basis of {x : rows·x = 0}, by Gauss–Jordan elimination in fractions."""
    m = [list(r) for r in rows]
    pivots: list[int] = []
    r = 0
    for c in range(n):
        p = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        piv = m[r][c]
        m[r] = [x / piv for x in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r])]
        pivots.append(c)
        r += 1
        if r == len(m):
            break
    basis = []
    for free in (c for c in range(n) if c not in pivots):
        v = [F(0)] * n
        v[free] = F(1)
        for i, pc in enumerate(pivots):
            v[pc] = -m[i][free]
        basis.append(v)
    return basis


# --------------------------------------------------------------------------- the designs


@dataclass(repr=False)
class Design:
    """A generated transmission: its YAML mapping and, independently of plantrain's reading
    of it, the rigid-view equations it stands for."""

    data: dict
    bodies: list[str]  # every body id, planets included, in file order
    meshes: list[dict[str, F]] = field(default_factory=list)  # Σ coef·ω = 0 per mesh
    joins: list[tuple[str, str]] = field(default_factory=list)  # links and shafts (b: ground)
    clutches: dict[str, tuple[str, str]] = field(default_factory=dict)
    brakes: dict[str, str] = field(default_factory=dict)
    exact: bool = True  # every set given by teeth (plantrain then gives exact ratios)

    @property
    def input(self) -> str:
        return self.data["input"]

    @property
    def output(self) -> str:
        return self.data["output"]

    @property
    def elements(self) -> list[str]:
        return [*self.clutches, *self.brakes]

    @property
    def text(self) -> str:
        return yaml.safe_dump(self.data, sort_keys=False)

    def __repr__(self) -> str:  # the YAML itself is in the notes of a failing example
        return f"Design({self.data.get('title', '?')!r})"

    def _repr_pretty_(self, p, cycle) -> None:  # how Hypothesis prints a failing example
        p.text(repr(self))


def _mesh_eq(a: str, z_a: int, b: str, z_b: int, carrier: str, internal: bool) -> dict[str, F]:
    """Pitch-point speeds relative to the carrier: z_a(ω_a − ω_c) ∓ z_b(ω_b − ω_c) = 0 with
    + for an external mesh (the two turn opposite ways in the carrier frame), − internal."""
    s = -1 if internal else 1
    eq: dict[str, F] = {}
    for body, coef in ((a, F(z_a)), (carrier, F(-z_a)), (b, F(s * z_b)), (carrier, F(-s * z_b))):
        eq[body] = eq.get(body, F(0)) + coef
    return eq


def _log_uniform(lo: float, hi: float):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: float(f"{10.0**e:.4g}"))


CENTRAL = ("sun", "carrier", "ring")


class _Builder:
    """The pieces of one random design as they are drawn (in a fixed order, so derandomized
    runs see the same examples), and the YAML mapping they make."""

    def __init__(self, draw, extreme: bool) -> None:
        self.draw = draw
        self.inertia = _log_uniform(1e-8, 10.0) if extreme else _log_uniform(1e-5, 1e-1)
        self.mesh_k = _log_uniform(1e3, 1e11) if extreme else _log_uniform(1e7, 1e9)
        self.mesh_c = (
            st.one_of(st.just(0.0), _log_uniform(1.0, 1e8))
            if extreme
            else st.sampled_from([0.0, 100.0, 820.0, 2000.0])
        )
        self.shaft_c = st.sampled_from([0.0, 1.0, 1e3, 1e6] if extreme else [0.0, 0.5, 2.0, 10.0])
        self.bodies: list[dict] = []
        self.sets: list[dict] = []
        self.centrals: list[str] = []  # central members (sun, carrier, ring), in order
        self.set_of: dict[str, set[int]] = {}  # central member -> the sets it belongs to
        self.links: list[dict] = []
        self.shafts: list[dict] = []
        self.d = Design(data={}, bodies=[])

    def new_body(self, bid: str, kind: str) -> str:
        self.bodies.append({"id": bid, "kind": kind, "inertia": self.draw(self.inertia)})
        self.d.bodies.append(bid)
        return bid

    def add_shaft(self, a: str, b: str) -> None:
        self.shafts.append(
            {
                "id": f"k{len(self.shafts) + 1}",
                "between": [a, b],
                "stiffness": self.draw(_log_uniform(1e3, 1e6)),
                "damping": self.draw(self.shaft_c),
            }
        )
        self.d.joins.append((a, b))

    def add_set(self, k: int) -> None:
        """Set k: simple or double-pinion, by teeth or radii, joined to the sets before it by
        a link, a shaft or a shared member."""
        draw = self.draw
        double = draw(st.integers(0, 3)) == 0
        z_s = draw(st.integers(12, 60))
        shared: tuple[str, str] | None = None  # (role, existing body)
        joint = None
        if k > 1:
            joint = draw(st.sampled_from(["link", "shaft", "share"]))
            if joint == "share":
                shared = (draw(st.sampled_from(CENTRAL)), draw(st.sampled_from(self.centrals)))
        members: dict[str, str] = {}
        for role in CENTRAL:
            if shared is not None and shared[0] == role:
                members[role] = shared[1]
            else:
                members[role] = self.new_body(f"{role[0]}{k}", role)
        teeth, roles = self._gears(k, double, z_s, members)
        ps: dict = {
            "id": f"set{k}",
            "type": "double-pinion" if double else "simple",
            "carrier": members["carrier"],
            "members": roles,
            "planets": draw(st.integers(3, 5)),
        }
        module = draw(st.sampled_from([0.001, 0.0015, 0.002, 0.003]))
        if draw(st.integers(0, 3)) == 0:  # base radii instead of teeth
            alpha = math.radians(20.0)
            ps["radii"] = {r: module * z * math.cos(alpha) / 2 for r, z in teeth.items()}
            self.d.exact = False
        else:
            ps["teeth"] = teeth
            ps["module"] = module
        if draw(st.integers(0, 3)) == 0:  # the set's own mesh properties
            names = ["sun_planet", "planet_planet", "ring_planet"] if double else None
            names = names or ["sun_planet", "ring_planet"]
            ps["meshes"] = {
                name: {"stiffness": draw(self.mesh_k), "damping": draw(self.mesh_c)}
                for name in names
            }
        self.sets.append(ps)
        mine = [members[r] for r in CENTRAL]
        if joint in ("link", "shaft"):
            a = draw(st.sampled_from(mine))
            b = draw(st.sampled_from(self.centrals))
            if joint == "link":
                self.links.append({"id": f"L{len(self.links) + 1}", "between": [a, b]})
                self.d.joins.append((a, b))
            else:
                self.add_shaft(a, b)
        for bid in mine:
            if bid not in self.set_of:
                self.centrals.append(bid)
            self.set_of.setdefault(bid, set()).add(k - 1)

    def _gears(
        self, k: int, double: bool, z_s: int, members: dict[str, str]
    ) -> tuple[dict[str, int], dict[str, str]]:
        """Set k's planets, tooth counts and mesh equations: (teeth, member of each role)."""
        draw, c = self.draw, members["carrier"]
        if double:
            z_i, z_o = draw(st.integers(10, 30)), draw(st.integers(10, 30))
            z_r = z_s + 2 * (z_i + z_o)
            pi, po = self.new_body(f"pi{k}", "planet"), self.new_body(f"po{k}", "planet")
            self.d.meshes += [
                _mesh_eq(members["sun"], z_s, pi, z_i, c, internal=False),
                _mesh_eq(pi, z_i, po, z_o, c, internal=False),
                _mesh_eq(members["ring"], z_r, po, z_o, c, internal=True),
            ]
            teeth = {"sun": z_s, "planet_inner": z_i, "planet_outer": z_o, "ring": z_r}
            roles = {"sun": members["sun"], "planet_inner": pi, "planet_outer": po}
            return teeth, roles | {"ring": members["ring"]}
        z_p = draw(st.integers(10, 40))
        z_r = z_s + 2 * z_p
        p = self.new_body(f"p{k}", "planet")
        self.d.meshes += [
            _mesh_eq(members["sun"], z_s, p, z_p, c, internal=False),
            _mesh_eq(members["ring"], z_r, p, z_p, c, internal=True),
        ]
        return {"sun": z_s, "planet": z_p, "ring": z_r}, {
            "sun": members["sun"],
            "planet": p,
            "ring": members["ring"],
        }

    def add_links(self) -> None:
        """Extra permanent links between members of different sets, now and then one to
        ground."""
        between = [lk["between"] for lk in self.links]
        pairs = [
            (a, b)
            for a, b in itertools.combinations(self.centrals, 2)
            if not self.set_of[a] & self.set_of[b]
            and [a, b] not in between
            and [b, a] not in between
        ]
        if pairs:
            for a, b in self.draw(st.lists(st.sampled_from(pairs), max_size=2, unique=True)):
                self.links.append({"id": f"L{len(self.links) + 1}", "between": [a, b]})
                self.d.joins.append((a, b))
        if self.draw(st.integers(0, 9)) == 0:
            a = self.draw(st.sampled_from(self.centrals))
            self.links.append({"id": f"L{len(self.links) + 1}", "between": [a, GROUND]})
            self.d.joins.append((a, GROUND))

    def ends(self) -> dict[str, str]:
        """Input and output on two different members, or on shafts springing from them."""
        m_in = self.draw(st.sampled_from(self.centrals))
        m_out = self.draw(st.sampled_from([c for c in self.centrals if c != m_in]))
        ends = {}
        for end, member in (("in", m_in), ("out", m_out)):
            if self.draw(st.integers(0, 2)) == 0:
                ends[end] = self.new_body(f"{end}_shaft", "shaft")
                self.add_shaft(ends[end], member)
            else:
                ends[end] = member
        return ends

    def elements(self, max_elements: int) -> tuple[list[dict], list[dict]]:
        """Shift elements: clutches between two members (any sets), brakes on members."""
        clutch_pairs = list(itertools.combinations(self.centrals, 2))
        chosen = self.draw(st.lists(st.sampled_from(clutch_pairs), max_size=3, unique=True))
        room = min(3, max_elements - len(chosen))
        held = self.draw(st.lists(st.sampled_from(self.centrals), max_size=room, unique=True))
        clutches = []
        for i, (a, b) in enumerate(chosen, 1):
            clutches.append({"id": f"C{i}", "between": [a, b]})
            self.d.clutches[f"C{i}"] = (a, b)
        brakes = []
        for i, b in enumerate(held, 1):
            brakes.append({"id": f"B{i}", "body": b})
            self.d.brakes[f"B{i}"] = b
        return clutches, brakes


@st.composite
def designs(draw, max_sets: int = 4, max_elements: int = 5, extreme: bool = False) -> Design:
    """A random valid transmission. ``extreme`` widens the physical values far beyond real
    gearboxes (inertias 1e-8–10 kg·m², mesh stiffness 1e3–1e11 N/m, damping to 1e8 N·s/m,
    overdamped modes among them): analyses that must not break get those too."""
    n_sets = draw(st.integers(1, max_sets))
    b = _Builder(draw, extreme)
    for k in range(1, n_sets + 1):
        b.add_set(k)
    b.add_links()
    ends = b.ends()
    clutches, brakes = b.elements(max_elements)
    d = b.d
    d.data = {
        "title": f"random transmission of {n_sets} planetary sets",
        "input": ends["in"],
        "output": ends["out"],
        "bodies": b.bodies,
        "planetary_sets": b.sets,
        "mesh_defaults": {"stiffness": draw(b.mesh_k), "damping": draw(b.mesh_c)},
    }
    for key, items in (("shafts", b.shafts), ("links", b.links)):
        if items:
            d.data[key] = items
    if clutches:
        d.data["clutches"] = clutches
    if brakes:
        d.data["brakes"] = brakes
    return d


# --------------------------------------------------------------------------- expected view


@dataclass(frozen=True)
class Expected:
    kind: str
    dof: int
    rows: int  # constraint rows: meshes, shafts, links, engaged elements
    rank: int
    ratio: F | None = None  # ω_in / ω_out
    speeds: dict[str, F | None] | None = None  # ω / ω_in; None: not fixed by the input


def constraint_rows(d: Design, engaged) -> list[list[F]]:
    """The rigid view's equations over ``d.bodies``: meshes, links and shafts, engaged
    elements."""
    idx = {b: i for i, b in enumerate(d.bodies)}
    rows: list[list[F]] = []

    def eq(coefs: dict[str, F]) -> None:
        row = [F(0)] * len(idx)
        for body, c in coefs.items():
            if body != GROUND:
                row[idx[body]] += c
        rows.append(row)

    for m in d.meshes:
        eq(m)
    for a, b in d.joins:
        eq({a: F(1), b: F(-1)})
    for e in engaged:
        if e in d.clutches:
            a, b = d.clutches[e]
            eq({a: F(1), b: F(-1)})
        else:
            eq({d.brakes[e]: F(1)})
    return rows


def expected_state(d: Design, engaged) -> Expected:
    names = d.bodies
    n = len(names)
    idx = {b: i for i, b in enumerate(names)}
    rows = constraint_rows(d, engaged)
    basis = _null_basis(rows, n)
    dof = len(basis)
    rank = n - dof
    i, o = idx[d.input], idx[d.output]
    turning = [v for v in basis if v[i] != 0]
    if not turning:
        return Expected("tie-up", dof, len(rows), rank)
    if all(v[o] == 0 for v in basis):
        return Expected("output-held", dof, len(rows), rank)
    # the motions with the input at rest: a body is fixed by the input if none of them moves it
    still = _null_basis([*rows, [F(int(j == i)) for j in range(n)]], n)

    def fixed(j: int) -> bool:
        return all(v[j] == 0 for v in still)

    if not fixed(o):
        return Expected("neutral", dof, len(rows), rank)
    ref = turning[0]
    speeds = {b: (ref[j] / ref[i] if fixed(j) else None) for b, j in idx.items()}
    return Expected("drive", dof, len(rows), rank, ref[i] / ref[o], speeds)


def _states(d: Design):
    for size in range(len(d.elements) + 1):
        yield from itertools.combinations(d.elements, size)


def _engage_args(state) -> list[str]:
    return [arg for e in state for arg in ("--engage", e)]


# --------------------------------------------------------------------------- the oracle itself


def _textbook(ring_held: bool) -> Design:
    z_s, z_p = 30, 21
    z_r = z_s + 2 * z_p
    d = Design(data={"input": "s", "output": "r"}, bodies=["s", "p", "c", "r"])
    d.meshes = [_mesh_eq("s", z_s, "p", z_p, "c", False), _mesh_eq("r", z_r, "p", z_p, "c", True)]
    d.brakes = {"B_c": "c", "B_r": "r"}
    if ring_held:
        d.data["output"] = "c"
    return d


def test_oracle_on_textbook_cases():
    # carrier held: sun -> ring = -z_r/z_s; the planet turns -z_s/z_p as fast as the sun
    e = expected_state(_textbook(False), ["B_c"])
    assert (e.kind, e.dof, e.ratio) == ("drive", 1, F(-72, 30))
    assert e.speeds == {"s": 1, "p": F(-30, 21), "c": 0, "r": F(-30, 72)}
    # ring held: sun -> carrier = 1 + z_r/z_s
    e = expected_state(_textbook(True), ["B_r"])
    assert (e.kind, e.dof, e.ratio) == ("drive", 1, 1 + F(72, 30))
    # nothing held: two dof, the carrier is not fixed by the sun
    assert expected_state(_textbook(True), []).kind == "neutral"
    # both held: the sun cannot turn
    assert expected_state(_textbook(True), ["B_c", "B_r"]).kind == "tie-up"
    # ring held, output on the ring
    assert expected_state(_textbook(False), ["B_r"]).kind == "output-held"


def test_oracle_on_the_ev_mst_preset_first_gear():
    """The ev-mst preset's gear 1 (C_co + C_ru1, 3.996) from its radii, written out here."""
    r = {"1": (F("0.0239"), F("0.0239"), F("0.0716")), "2": (F("0.0358"), F("0.0119"), F("0.0597"))}
    bodies, meshes = [], []
    for train in "uo":
        for k in "12":
            s, p, c, ring = (f"{x}{train}{k}" for x in "spcr")
            bodies += [s, p, c, ring]
            rs, rp, rr = r[k]
            meshes += [_mesh_eq(s, rs, p, rp, c, False), _mesh_eq(ring, rr, p, rp, c, True)]
    d = Design(data={"input": "su1", "output": "so2"}, bodies=bodies, meshes=meshes)
    d.joins = [("su1", "su2"), ("cu1", "cu2"), ("cu2", "co1"), ("so1", "so2"), ("co1", "co2")]
    d.clutches = {"C_cu": ("cu2", "su2"), "C_co": ("co1", "so1")}
    d.brakes = {"C_ru1": "ru1", "C_ru2": "ru2", "C_ro1": "ro1", "C_ro2": "ro2"}
    e = expected_state(d, ["C_co", "C_ru1"])
    assert e.kind == "drive" and float(e.ratio) == pytest.approx(1 + 0.0716 / 0.0239)
    # the modal view of the same state: 16 bodies less the merged ones, one rigid-body mode
    t = loads(Path(__file__).resolve().parents[1].joinpath("configs/ev_mst.yaml").read_text())
    g = build_graph(t)
    full = assemble(g)
    assert modes(full, reduce(full, merge(g, ["C_co", "C_ru1"]))).rigid_body_modes == e.dof == 1


# --------------------------------------------------------------------------- 1-2. rigid view


def _close(a: float, b: float, rel: float = 1e-7, abs_: float = 1e-9) -> bool:
    return abs(a - b) <= rel * max(abs(a), abs(b)) + abs_


def test_rigid_view_matches_willis_in_fractions():
    """Every state of 100 random designs against the fractions oracle; the examples must
    include every class, exact and floating drives, idle members, indeterminate drives and
    open elements, or part of the comparison below would never run."""
    seen: Counter[str] = Counter()

    @_settings(100)
    @given(designs())
    def check(d: Design) -> None:
        note(d.text)
        t = loads(d.text)
        results = analyse_all(build_graph(t))
        assert sorted(r.engaged for r in results) == sorted(tuple(sorted(s)) for s in _states(d))
        for r in results:
            e = expected_state(d, r.engaged)
            where = (
                f"state {r.engaged}: plantrain {r.kind} dof {r.dof}, expected {e.kind} dof {e.dof}"
            )
            assert (r.kind, r.dof) == (e.kind, e.dof), where
            seen[e.kind] += 1
            if e.kind != "drive":
                assert r.ratio is None and r.ratio_exact is None, where
                continue
            assert _close(r.ratio, float(e.ratio)), f"{where}: ratio {r.ratio} vs {e.ratio}"
            seen["exact drive" if d.exact else "float drive"] += 1
            if d.exact:
                assert r.ratio_exact == e.ratio, (
                    f"{where}: exact ratio {r.ratio_exact} vs {e.ratio}"
                )
            else:
                assert r.ratio_exact is None
            for body, mu in e.speeds.items():
                got = r.speeds[body]
                if mu is None:
                    assert got is None, f"{where}: {body} idle, plantrain gives {got}"
                else:
                    assert got is not None and _close(got, float(mu)), (
                        f"{where}: {body} {got} vs {mu}"
                    )
            assert set(r.idle) == {b for b, mu in e.speeds.items() if mu is None}
            seen["idle"] += bool(r.idle)
            for cid, (a, b) in d.clutches.items():
                if cid not in r.engaged:
                    sa, sb = e.speeds[a], e.speeds[b]
                    want = None if sa is None or sb is None else float(sa - sb)
                    got = r.slips[cid]
                    assert (got is None) == (want is None) and (want is None or _close(got, want))
                    seen["clutch slip"] += want is not None
            for bid, body in d.brakes.items():
                if bid not in r.engaged:
                    want, got = e.speeds[body], r.slips[bid]
                    assert (got is None) == (want is None)
                    assert want is None or _close(got, float(want))
                    seen["brake slip"] += want is not None
            # unit input torque, lossless: output torque = ratio, the housing takes the rest
            assert r.redundancy == e.rows - e.rank, where
            assert r.indeterminate == (e.rows > e.rank)
            seen["indeterminate"] += r.indeterminate
            assert _close(r.output_torque, float(e.ratio), rel=1e-6, abs_=1e-8), where
            assert _close(r.housing_torque, 1 - float(e.ratio), rel=1e-6, abs_=1e-6), where

    check()
    wanted = ["tie-up", "neutral", "output-held", "drive", "exact drive", "float drive"]
    wanted += ["idle", "indeterminate", "clutch slip", "brake slip"]
    assert all(seen[k] > 0 for k in wanted), seen


# --------------------------------------------------------------------------- 3. matrices, modes


@_settings(40)
@given(designs())
def test_reduced_matrices_and_rigid_body_modes(d: Design):
    note(d.text)
    t = loads(d.text)
    g = build_graph(t)
    full = assemble(g)
    for state in _states(d):
        e = expected_state(d, state)
        system = reduce(full, merge(g, state))
        M, K, C = system.M, system.K, system.C
        n = M.shape[0]
        where = f"state {state}: {n} coordinates, expected dof {e.dof}"
        if n == 0:
            assert e.dof == 0, where
            continue
        np.linalg.cholesky(M)  # M ≻ 0
        for X in (K, C):
            assert np.allclose(X, X.T, rtol=0, atol=1e-12 * max(np.abs(X).max(), 1e-300))
        for X in (K, C):
            ev = np.linalg.eigvalsh(X)
            assert ev.min() >= -1e-9 * max(np.abs(ev).max(), 1e-300), where  # ⪰ 0
        m = modes(full, system)
        assert m.rigid_body_modes == e.dof, where
        assert len(m.omega) == n - e.dof, where
        # K·φ = ω²·M·φ: exactly dof zero roots, the rest clearly positive
        w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
        top = max(np.abs(w2).max(), 1e-300)
        assert np.sum(w2 <= 1e-10 * top) == e.dof, f"{where}: ω² = {w2}"
        assert np.all(np.isfinite(m.omega)) and np.all(m.omega > 0), where
        assert np.allclose(np.sort(m.omega**2), np.sort(w2)[e.dof :], rtol=1e-8), where
        # the mass-normalised shapes: φᵀMφ = I
        assert np.allclose(m.shapes.T @ M @ m.shapes, np.eye(n - e.dof), atol=1e-8), where


# --------------------------------------------------------------------------- 4. the CLI


def test_cli_modal_never_fails_internally():
    """`plantrain modal` on extreme random models exits 0 or refuses (2), never 1; most runs
    succeed, and a successful one reports its rigid-body modes (text and JSON)."""
    codes: Counter[int] = Counter()

    @_settings(12)
    @given(designs(extreme=True), st.data())
    def check(d: Design, data) -> None:
        note(d.text)
        states = list(_states(d))
        picked = data.draw(st.lists(st.sampled_from(states), min_size=1, max_size=4, unique=True))
        planets = data.draw(st.sampled_from(["lumped", "lumped", "individual"]))
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "train.yaml"
            path.write_text(d.text)
            for state in picked:
                for extra in ([], ["--json"]):
                    argv = ["modal", str(path), *_engage_args(state), "--planets", planets]
                    out, err = io.StringIO(), io.StringIO()
                    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                        rc = cli_main([*argv, *extra])
                    assert rc != 1, f"plantrain {' '.join(argv[2:])} exit 1:\n{err.getvalue()}"
                    codes[rc] += 1
                    if rc == 0 and extra:
                        assert isinstance(json.loads(out.getvalue())["rigid_body_modes"], int)
                    elif rc == 0:
                        assert "rigid-body mode" in out.getvalue()

    check()
    assert codes[0] > codes[2], codes


# --------------------------------------------------------------------------- 5. simulation


def _initial_speeds(draw, d: Design, engaged) -> dict[str, float]:
    speed = draw(st.floats(-300, 300).map(lambda x: round(x, 2)))
    if draw(st.integers(0, 2)) == 0:
        # the input alone: plantrain fills the others when the state is a drive without idle
        # members; else they start at rest and the meshes take the shock
        return {d.input: speed}
    # a rigid motion the initial state allows, given for every body, fastest at |speed|
    basis = _null_basis(constraint_rows(d, engaged), len(d.bodies))
    weights = [draw(st.integers(-3, 3)) for _ in basis]
    v = [sum((w * b[j] for w, b in zip(weights, basis)), F(0)) for j in range(len(d.bodies))]
    top = max((abs(x) for x in v), default=F(0))
    scale = abs(speed) / float(top) if top else 0.0
    return {b: round(float(x) * scale, 9) for b, x in zip(d.bodies, v)}


@st.composite
def scenarios(draw, d: Design) -> dict:
    duration = draw(st.sampled_from([0.01, 0.02, 0.05]))
    engaged = draw(st.lists(st.sampled_from(d.elements), unique=True)) if d.elements else []
    value = draw(st.floats(-50, 50).map(lambda x: round(x, 3)))
    if draw(st.booleans()):
        torque = {"type": "constant", "body": d.input, "value": value}
    else:
        end = draw(st.sampled_from([0.25, 0.5, 1.0])) * duration
        torque = {"type": "ramp", "body": d.input, "start": 0.0, "end": end, "final": value}
        torque["initial"] = draw(st.sampled_from([0.0, -value / 2]))
    if draw(st.booleans()):
        load = {"type": "vehicle", "body": d.output, "inertia": draw(_log_uniform(1e-2, 10.0))}
        load["rolling"] = draw(st.sampled_from([0.0, 0.5, 5.0]))
        load["aero"] = draw(st.sampled_from([0.0, 1e-4, 1e-2]))
    else:
        load = {"type": "viscous", "body": d.output, "coefficient": draw(st.floats(0, 1))}
    sc: dict = {
        "title": "random scenario",
        "transmission": "train.yaml",
        "duration": duration,
        "step": 1.0e-4,
        "sample_rate": 1000,
        "initial_engaged": engaged,
        "initial_speeds": _initial_speeds(draw, d, engaged),
        "torques": [torque],
        "loads": [load],
    }
    if draw(st.integers(0, 2)) == 0:
        sc["friction"] = [
            {
                "body": d.input,
                "static": draw(st.sampled_from([0.1, 0.5])),
                "viscous": draw(st.sampled_from([0.0, 0.02])),
            }
        ]
    if draw(st.integers(0, 2)) == 0:
        sc["backlash"] = {"default": draw(st.sampled_from([5e-6, 2.5e-5]))}
    free = [e for e in d.elements if e not in engaged]
    if free:
        target = draw(st.sampled_from(free))
        at = draw(st.integers(0, int(round(duration / 1e-4)))) * 1e-4
        sc["schedule"] = [{"time": round(at, 6), "engage": [target]}]
        if draw(st.booleans()):
            sc["elements"] = {
                target: {
                    "model": "friction",
                    "capacity": draw(_log_uniform(5.0, 500.0)),
                    "fill_time": draw(st.sampled_from([0.0, 0.002, 0.01])),
                }
            }
    return sc


_LOSSES = ("damping", "clutch_slip", "friction", "drag", "impacts")


@pytest.mark.kernel
@_settings(30, shrink=_SHRINK_RUNS)
@given(st.data())
def test_random_scenarios_stay_finite_and_balance_energy(data):
    d = data.draw(designs(max_sets=3, max_elements=4))
    sc = data.draw(scenarios(d))
    note(d.text)
    note(yaml.safe_dump(sc, sort_keys=False))
    with tempfile.TemporaryDirectory() as tmp:
        Path(tmp, "train.yaml").write_text(d.text)
        Path(tmp, "scenario.yaml").write_text(yaml.safe_dump(sc, sort_keys=False))
        scenario, t = load_scenario(Path(tmp, "scenario.yaml"))
        r = simulate(scenario, t)
    assert np.all(np.isfinite(r.theta)) and np.all(np.isfinite(r.omega))
    e = r.energy
    assert all(math.isfinite(v) for v in e.values()), e
    scale = abs(e["source_work"]) + e["stored_initial"] + e["stored_final"]
    scale += sum(abs(e[k]) for k in _LOSSES)
    # passive elements only: the stored energy grows by the source work at most, whatever
    # the account books where
    gain = e["stored_final"] - e["stored_initial"]
    assert gain <= e["source_work"] + 1e-6 * scale, f"stored energy grew by {gain}: {e}"
    for k in _LOSSES:
        assert e[k] >= -1e-9 * scale, f"negative loss {k}: {e}"
    assert abs(e["balance_error"]) <= 1e-6 * scale, e


@pytest.mark.kernel
def test_a_friction_clutch_on_a_ringing_sun_creates_no_energy(write_scenario):
    """Found by the property above (shrunk by hand): a light sun rings against its planets
    (9.5e4 rad/s, a period of 66 µs, under the 100 µs step) while a friction clutch joins
    it to the ring. Coulomb friction can only take energy out, so with no source the stored
    energy must fall."""
    train = {
        "title": "one simple set, a friction clutch between sun and ring",
        "input": "s1",
        "output": "r1",
        "bodies": [
            {"id": "s1", "kind": "sun", "inertia": 1.0e-5},
            {"id": "c1", "kind": "carrier", "inertia": 0.1},
            {"id": "r1", "kind": "ring", "inertia": 0.08873},
            {"id": "p1", "kind": "planet", "inertia": 5.0e-4},
        ],
        "planetary_sets": [
            {
                "id": "set1",
                "carrier": "c1",
                "members": {"sun": "s1", "planet": "p1", "ring": "r1"},
                "planets": 3,
                "teeth": {"sun": 12, "planet": 29, "ring": 70},
                "module": 0.003,
            }
        ],
        "mesh_defaults": {"stiffness": 1.0e8},
        "clutches": [{"id": "C", "between": ["s1", "r1"]}],
    }
    scenario = {
        "title": "the sun spinning, everything else at rest, the clutch applied at once",
        "transmission": "train.yaml",
        "duration": 0.005,
        "initial_speeds": {"s1": 10.0},
        "schedule": [{"time": 0.0, "engage": ["C"]}],
        "elements": {"C": {"model": "friction", "capacity": 10.0}},
    }
    r = simulate(*load_scenario(write_scenario(train, scenario)))
    e = r.energy
    assert e["source_work"] == 0.0
    assert e["stored_final"] <= e["stored_initial"], e
    assert e["clutch_slip"] >= 0.0, e


@pytest.mark.kernel
def test_energy_closes_across_contact_changes_of_a_damped_mesh(write_scenario):
    """Found by the property above (shrunk, then cut by hand): a double-pinion set with its
    ring linked to its sun, backlash 5 µm and damped meshes; the sun is braked at 0.6 ms.
    Two contact changes; the account misses 1.4e-10 J of 4.7e-6 J moved (3e-5). Without
    backlash, without ring–planet damping, at event_resolution 16 or with h = 1e-5 it
    closes to 1e-9 or better, so the bound here is not beyond the method."""
    z = {"sun": 0.016914467174146353, "planet_inner": 0.021143083967682937}
    z |= {"planet_outer": 0.042286167935365875, "ring": 0.143772970980244}
    train = {
        "title": "one double-pinion set, ring linked to sun",
        "input": "s1",
        "output": "c1",
        "bodies": [
            {"id": "s1", "kind": "sun", "inertia": 1.0e-5},
            {"id": "c1", "kind": "carrier", "inertia": 0.1},
            {"id": "r1", "kind": "ring", "inertia": 1.0e-5},
            {"id": "pi1", "kind": "planet", "inertia": 0.1},
            {"id": "po1", "kind": "planet", "inertia": 0.1},
        ],
        "planetary_sets": [
            {
                "id": "set1",
                "type": "double-pinion",
                "carrier": "c1",
                "members": {
                    "sun": "s1",
                    "planet_inner": "pi1",
                    "planet_outer": "po1",
                    "ring": "r1",
                },
                "planets": 3,
                "radii": z,
            }
        ],
        "mesh_defaults": {"stiffness": 1.0e7, "damping": 2000.0},
        "links": [{"id": "L", "between": ["r1", "s1"]}],
        "brakes": [{"id": "B1", "body": "s1"}],
    }
    scenario = {
        "title": "a torque ramp on the sun, then the sun braked",
        "transmission": "train.yaml",
        "duration": 0.002,
        "torques": [
            {
                "type": "ramp",
                "body": "s1",
                "start": 0.0,
                "end": 0.0025,
                "initial": 0.0,
                "final": 1.0,
            }
        ],
        "backlash": {"default": 5.0e-6},
        "schedule": [{"time": 0.0006, "engage": ["B1"]}],
    }
    r = simulate(*load_scenario(write_scenario(train, scenario)))
    e = r.energy
    scale = abs(e["source_work"]) + e["stored_initial"] + e["stored_final"]
    scale += sum(abs(e[k]) for k in _LOSSES)
    assert abs(e["balance_error"]) <= 1e-6 * scale, e

"""Transmission file → graph: bodies and ground as nodes, meshes, shafts, links, clutches and
brakes as typed edges keyed ``(kind, id)``.

The graph is the one place the rest of plantrain reads the layout from. Edge order is the
file order, so every matrix built from it has the same row order on every run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import networkx as nx

from ..config.schema import GROUND, GearPair, Mesh, PlanetarySet, Transmission, user_error

PlanetModel = Literal["lumped", "individual"]


@dataclass(frozen=True)
class MeshEdge:
    """One mesh row δ = r_a(θ_a − θ_c) + sign·r_b(θ_b − θ_c); carrier ``None`` is a fixed axis.

    ``count`` is the number of identical planet meshes lumped into this row (n for a lumped
    planetary mesh, 1 otherwise); its stiffness and damping enter multiplied by ``count``.
    """

    id: str
    gear_a: str
    gear_b: str
    carrier: str | None
    r_a: float | None
    r_b: float | None
    sign: int
    count: int
    stiffness: float
    damping: float
    backlash: float
    teeth_a: int | None
    teeth_b: int | None
    owner: str


@dataclass(frozen=True)
class ShaftEdge:
    id: str
    a: str
    b: str
    stiffness: float
    damping: float


@dataclass(frozen=True)
class LinkEdge:
    id: str
    a: str
    b: str


@dataclass(frozen=True)
class ClutchEdge:
    id: str
    a: str
    b: str


@dataclass(frozen=True)
class BrakeEdge:
    id: str
    body: str

    @property
    def a(self) -> str:
        return self.body

    @property
    def b(self) -> str:
        return GROUND


def base_radius(teeth: int, module: float, pressure_angle_deg: float) -> float:
    """Base-circle radius of a gear: m·z·cos(α)/2."""
    return module * teeth * math.cos(math.radians(pressure_angle_deg)) / 2.0


def _radii(part: PlanetarySet | GearPair, role: str) -> tuple[float | None, int | None]:
    if part.radii is not None:
        return part.radii[role], None
    z = part.teeth[role]
    r = None if part.module is None else base_radius(z, part.module, part.pressure_angle)
    return r, z


def _mesh_props(given: Mesh | None, t: Transmission) -> Mesh:
    props = given if given is not None else t.mesh_defaults
    assert props is not None  # checks.check guarantees it
    return props


def _planet_copies(body_id: str, n: int, planets: PlanetModel) -> list[str]:
    return [body_id] if planets == "lumped" else [f"{body_id}.{k + 1}" for k in range(n)]


def build_graph(t: Transmission, planets: PlanetModel = "lumped") -> nx.MultiGraph:
    """The transmission as a graph.

    With ``planets="lumped"`` (the paper's assumption 3) each planet body is one node whose
    inertia counts n times. With ``"individual"`` each planet becomes n nodes ``p.1 … p.n``
    with its own meshes, which exposes the planet modes lumping hides.
    """
    g = nx.MultiGraph(title=t.title, input=t.input, output=t.output, planets=planets, order=[])

    def add(u: str, v: str, kind: str, element) -> None:
        g.add_edge(u, v, key=(kind, element.id), kind=kind, element=element)
        g.graph["order"].append((u, v, (kind, element.id)))

    planet_count: dict[str, int] = {}
    for ps in t.planetary_sets:
        for role, body_id in ps.members.items():
            if role.startswith("planet"):
                planet_count[body_id] = ps.planets
    for i, b in enumerate(t.bodies):
        n = planet_count.get(b.id, 1)
        if b.kind == "planet" and b.id not in planet_count:
            # checks.check refuses this first; a Transmission not built by it lands here
            raise user_error(
                t,
                f"planet '{b.id}' is in no planetary set",
                ("bodies", i, "kind"),
                "name it as a planet in a set's `members`, or give it another `kind`",
            )
        copies = _planet_copies(b.id, n, planets) if b.id in planet_count else [b.id]
        for name in copies:
            mult = n if planets == "lumped" else 1
            g.add_node(name, kind=b.kind, inertia=b.inertia * mult, body=b.id, count=mult)
    g.add_node(GROUND, kind="ground", inertia=0.0, body=GROUND, count=1)

    for ps in t.planetary_sets:
        for name, (role_a, role_b, internal) in ps.mesh_layout.items():
            props = _mesh_props(ps.meshes.get(name), t)
            r_a, z_a = _radii(ps, role_a)
            r_b, z_b = _radii(ps, role_b)
            a, b = ps.members[role_a], ps.members[role_b]
            copies_a = (
                _planet_copies(a, ps.planets, planets) if role_a.startswith("planet") else None
            )
            copies_b = (
                _planet_copies(b, ps.planets, planets) if role_b.startswith("planet") else None
            )
            k_count = ps.planets if planets == "lumped" else 1
            n_rows = 1 if planets == "lumped" else ps.planets
            for k in range(n_rows):
                ga = copies_a[k] if copies_a else a
                gb = copies_b[k] if copies_b else b
                mid = f"{ps.id}.{name}" + ("" if n_rows == 1 else f".{k + 1}")
                edge = MeshEdge(
                    mid,
                    ga,
                    gb,
                    ps.carrier,
                    r_a,
                    r_b,
                    -1 if internal else 1,
                    k_count,
                    props.stiffness,
                    props.damping,
                    props.backlash,
                    z_a,
                    z_b,
                    ps.id,
                )
                add(ga, gb, "mesh", edge)
    for gp in t.gear_pairs:
        props = _mesh_props(gp.mesh, t)
        a, b = gp.gears
        r_a, z_a = _radii(gp, a)
        r_b, z_b = _radii(gp, b)
        edge = MeshEdge(
            gp.id,
            a,
            b,
            None,
            r_a,
            r_b,
            -1 if gp.type == "internal" else 1,
            1,
            props.stiffness,
            props.damping,
            props.backlash,
            z_a,
            z_b,
            gp.id,
        )
        add(a, b, "mesh", edge)
    for s in t.shafts:
        e = ShaftEdge(s.id, s.between[0], s.between[1], s.stiffness, s.damping)
        add(e.a, e.b, "shaft", e)
    for lk in t.links:
        e = LinkEdge(lk.id, *lk.between)
        add(e.a, e.b, "link", e)
    for c in t.clutches:
        e = ClutchEdge(c.id, *c.between)
        add(e.a, e.b, "clutch", e)
    for br in t.brakes:
        e = BrakeEdge(br.id, br.body)
        add(e.a, GROUND, "brake", e)
    return g


def edges_of(g: nx.MultiGraph, kind: str) -> list:
    """Edge objects of one kind, in file order."""
    return [g.edges[u, v, key]["element"] for u, v, key in g.graph["order"] if key[0] == kind]


def coordinates_of(g: nx.MultiGraph) -> list[str]:
    """Full coordinate names: every node but ground, in file order."""
    return [n for n in g.nodes if n != GROUND]

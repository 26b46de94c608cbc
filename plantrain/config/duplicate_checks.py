"""Meshes written twice: a set or gear pair repeated is refused (its stiffness would count
twice), a mesh two sets share is warned (a planet meshing two rings can only be written so)."""

from __future__ import annotations

from typing import Any

from ..errors import AT, Issue, shorten
from .naming import meshes
from .schema import Transmission, Where


def duplicate_issues(t: Transmission) -> list[Issue]:
    """A set or gear pair written twice would count its mesh stiffness twice."""
    errors: list[Issue] = []
    sets: dict[tuple[Any, ...], int] = {}
    for i, ps in enumerate(t.planetary_sets):
        key = (ps.type, ps.carrier, tuple(sorted(ps.members.items())))
        if key not in sets:
            sets[key] = i
            continue
        first = t.planetary_sets[sets[key]]
        errors.append(
            Issue(
                f"set '{shorten(ps.id)}' repeats set '{shorten(first.id)}': the same carrier "
                "and members",
                ("planetary_sets", i, "members"),
                hint="its meshes would count twice (twice the stiffness); remove one "
                f"(set '{shorten(first.id)}' is at {AT})",
                cite=("planetary_sets", sets[key], "members"),
            )
        )
    pairs: dict[frozenset[str], int] = {}
    for i, gp in enumerate(t.gear_pairs):
        gears = frozenset(gp.gears)
        if gears not in pairs:
            pairs[gears] = i
            continue
        first_pair = t.gear_pairs[pairs[gears]]
        errors.append(
            Issue(
                f"gear pair '{shorten(gp.id)}' repeats '{shorten(first_pair.id)}': the same gears",
                ("gear_pairs", i, "gears"),
                hint="two gears mesh once; a second pair would double the mesh stiffness "
                f"(pair '{shorten(first_pair.id)}' is at {AT})",
                cite=("gear_pairs", pairs[gears], "gears"),
            )
        )
    return errors


def duplicate_mesh_warnings(t: Transmission) -> list[Issue]:
    """Two sets sharing two meshing members (e.g. sun and planet, each set with its own
    ring) hold the same mesh twice. A planet that meshes two rings can only be written so,
    hence a warning: the shared mesh's stiffness counts twice."""
    warnings: list[Issue] = []
    seen: dict[tuple[frozenset[str], str | None], str] = {}
    for m in meshes(t):
        key = (frozenset(m.gears), m.carrier)
        if key not in seen:
            seen[key] = m.id
            continue
        a, b = sorted(m.gears)
        # a set's mesh is named at its second member, a gear pair at its gears
        path: Where = (
            (*m.where, "members", m.keys[1]) if m.name is not None else (*m.where, "gears")
        )
        warnings.append(
            Issue(
                f"mesh '{shorten(m.id)}' joins '{shorten(a)}' and '{shorten(b)}' as "
                f"'{shorten(seen[key])}' does: its stiffness counts twice",
                path,
                hint="if the planet really meshes one sun and two rings, halve the shared "
                "mesh's stiffness in each set; otherwise check the members",
            )
        )
    return warnings

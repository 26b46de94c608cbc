"""Meshes written twice: a set or gear pair repeated is refused (its stiffness would count
twice), a mesh two sets share is warned (a planet meshing two rings can only be written so)."""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator
from typing import TypeVar

from ..errors import AT, Issue, shorten
from .naming import meshes
from .schema import Transmission, Where

K = TypeVar("K", bound=Hashable)


def _repeats(keys: Iterable[K]) -> Iterator[tuple[int, int]]:
    """``(i, first)`` for each item whose key an earlier item, at ``first``, already had."""
    seen: dict[K, int] = {}
    for i, key in enumerate(keys):
        first = seen.setdefault(key, i)
        if first != i:
            yield i, first


def duplicate_issues(t: Transmission) -> list[Issue]:
    """A set or gear pair written twice would count its mesh stiffness twice."""
    errors: list[Issue] = []
    sets = t.planetary_sets
    for i, j in _repeats((ps.type, ps.carrier, tuple(sorted(ps.members.items()))) for ps in sets):
        ps, first = sets[i], sets[j]
        errors.append(
            Issue(
                f"set '{shorten(ps.id)}' repeats set '{shorten(first.id)}': the same carrier "
                "and members",
                ("planetary_sets", i, "members"),
                hint="its meshes would count twice (twice the stiffness); remove one "
                f"(set '{shorten(first.id)}' is at {AT})",
                cite=("planetary_sets", j, "members"),
            )
        )
    pairs = t.gear_pairs
    for i, j in _repeats(frozenset(gp.gears) for gp in pairs):
        gp, first_pair = pairs[i], pairs[j]
        errors.append(
            Issue(
                f"gear pair '{shorten(gp.id)}' repeats '{shorten(first_pair.id)}': the same gears",
                ("gear_pairs", i, "gears"),
                hint="two gears mesh once; a second pair would double the mesh stiffness "
                f"(pair '{shorten(first_pair.id)}' is at {AT})",
                cite=("gear_pairs", j, "gears"),
            )
        )
    return errors


def duplicate_mesh_warnings(t: Transmission) -> list[Issue]:
    """Two sets sharing two meshing members (e.g. sun and planet, each set with its own
    ring) hold the same mesh twice. A planet that meshes two rings can only be written so,
    hence a warning: the shared mesh's stiffness counts twice."""
    warnings: list[Issue] = []
    ms = meshes(t)
    for i, j in _repeats((frozenset(m.gears), m.carrier) for m in ms):
        m = ms[i]
        a, b = sorted(m.gears)
        # a set's mesh is named at its second member, a gear pair at its gears
        path: Where = (
            (*m.where, "members", m.keys[1]) if m.name is not None else (*m.where, "gears")
        )
        warnings.append(
            Issue(
                f"mesh '{shorten(m.id)}' joins '{shorten(a)}' and '{shorten(b)}' as "
                f"'{shorten(ms[j].id)}' does: its stiffness counts twice",
                path,
                hint="if the planet really meshes one sun and two rings, halve the shared "
                "mesh's stiffness in each set; otherwise check the members",
            )
        )
    return warnings

"""Cross-reference and physical checks of a parsed transmission: what is refused (unknown ids,
impossible geometry, shared planets that cannot be, duplicates) and, through
:mod:`plantrain.config.diagnostics`, what is only warned. ``docs/yaml.md`` lists every check."""

from __future__ import annotations

import math
from typing import Any

from ..errors import Issue, shorten
from .diagnostics import oddities, ring_fit
from .io import SourceMap
from .messages import close_matches, did_you_mean
from .schema import (
    GROUND,
    TEETH_MAX,
    TEETH_MIN,
    Geared,
    GearPair,
    PlanetarySet,
    Transmission,
    Where,
    geometry,
    geometry_name,
    pitch_radius,
    size_word,
)

# a planet role -> (the member whose mesh places its axis, +1 outside it / −1 inside it)
_PLANET_ARM: dict[tuple[str, str], tuple[str, int]] = {
    ("simple", "planet"): ("sun", 1),
    ("double-pinion", "planet_inner"): ("sun", 1),
    ("double-pinion", "planet_outer"): ("ring", -1),
    ("ravigneaux", "planet_short"): ("sun_short", 1),
    ("ravigneaux", "planet_long"): ("sun_long", 1),
}

#: a planet's distance from the axis may differ between two sets by this much before it
#: is refused (profile shift moves a centre distance by a few per cent, no more) ...
ARM_REFUSE = 0.05
#: ... and by this much before it is warned (the ring-fit tolerance)
ARM_WARN = 0.02


def _line(smap: SourceMap, path: Where) -> str:
    line, _ = smap.locate(path)
    return f"line {line}" if line is not None else "above"


def _geometry_issues(part: Geared, where: Where, roles, smap: SourceMap) -> list[Issue]:
    issues = []
    geo = geometry(part)
    name = geometry_name(part)
    for role in roles:
        if role not in geo:
            issues.append(
                smap.issue(
                    f"no {name[:-1] if name == 'radii' else 'tooth count'} for '{role}'",
                    (*where, name),
                    f"give `{role}:` under `{name}`",
                )
            )
    for role in geo:
        if role not in roles:
            issues.append(
                smap.issue(
                    f"'{shorten(role)}' is not a member here",
                    (*where, name, role),
                    did_you_mean(role, list(roles), f"members: {', '.join(roles)}"),
                    at_key=True,
                )
            )
    if part.teeth is not None:
        for role, z in part.teeth.items():
            if not TEETH_MIN <= z <= TEETH_MAX:
                issues.append(
                    smap.issue(
                        f"{shorten(z)} teeth for '{shorten(role)}' is no gear",
                        (*where, "teeth", role),
                        f"a gear has {TEETH_MIN} to {TEETH_MAX} teeth; check the value",
                    )
                )
    return issues


def _ring_size(ps: PlanetarySet, where: Where, smap: SourceMap) -> list[Issue]:
    """The ring gear surrounds every other gear of its set: it must be the largest."""
    geo = geometry(ps)
    for role in ps.roles:
        if role != "ring" and geo["ring"] <= geo[role]:
            return [
                smap.issue(
                    f"the ring ({size_word(ps, 'ring')}) is no larger than the {role} "
                    f"({size_word(ps, role)})",
                    (*where, geometry_name(ps), "ring"),
                    "an internal ring gear surrounds the sun and the planets, so it has more "
                    "teeth (a larger radius) than each; are two members swapped?",
                )
            ]
    return []


def _internal_size(gp: GearPair, where: Where, smap: SourceMap) -> list[Issue]:
    a, b = gp.gears
    if gp.type != "internal" or a == b or geometry(gp)[b] > geometry(gp)[a]:
        return []
    return [
        smap.issue(
            f"the internal gear '{shorten(b)}' ({size_word(gp, b)}) is no larger than "
            f"'{shorten(a)}' "
            f"({size_word(gp, a)})",
            (*where, geometry_name(gp), b),
            "in an internal pair the second gear is the ring that surrounds the first; "
            "swap the gears or check the values",
        )
    ]


def check(t: Transmission, smap: SourceMap) -> tuple[list[Issue], list[Issue]]:
    """Cross-reference, consistency and physical checks: (errors, warnings).

    Errors are what the model cannot represent or would get silently wrong; warnings are
    what is legal but most likely a mistake. Warnings are only looked for in a file
    without errors."""
    errors: list[Issue] = []
    body_ids = t.body_ids
    known = set(body_ids)

    # duplicate ids, over bodies and elements together: `--engage ID` must be unambiguous
    seen: dict[str, Where] = {}
    groups = [("bodies", t.bodies), ("planetary_sets", t.planetary_sets)]
    groups += [("gear_pairs", t.gear_pairs), ("shafts", t.shafts), ("links", t.links)]
    groups += [("clutches", t.clutches), ("brakes", t.brakes)]
    for name, items in groups:
        for i, item in enumerate(items):
            path = (name, i, "id")
            if item.id == GROUND:
                errors.append(smap.issue("'ground' is reserved", path, "pick another id"))
            elif item.id in seen:
                errors.append(
                    smap.issue(
                        f"id '{shorten(item.id)}' is used twice",
                        path,
                        f"first used at {_line(smap, seen[item.id])} "
                        f"({'.'.join(map(str, seen[item.id][:1]))}); "
                        "every body and element needs its own id",
                    )
                )
            else:
                seen[item.id] = path

    def ref(body_id: str, path: Where, ground_ok: bool = False) -> bool:
        if body_id in known or (ground_ok and body_id == GROUND):
            return True
        close = close_matches(body_id, body_ids + ([GROUND] if ground_ok else []))
        errors.append(
            smap.issue(
                f"unknown body '{shorten(body_id)}'",
                path,
                f"did you mean {close}?" if close else "declare it under `bodies`",
            )
        )
        return False

    ref(t.input, ("input",))
    ref(t.output, ("output",))
    if t.input == t.output:
        errors.append(
            smap.issue(
                "input and output are the same body",
                ("output",),
                "the output is the body that drives the load; name another body",
            )
        )

    sound_sets: list[int] = []  # sets whose references and geometry are complete
    planet_carrier: dict[str, str] = {}
    for i, ps in enumerate(t.planetary_sets):
        where = ("planetary_sets", i)
        errors_before = len(errors)
        ref(ps.carrier, (*where, "carrier"))
        for role in ps.members:
            if role not in ps.roles:
                errors.append(
                    smap.issue(
                        f"'{shorten(role)}' is not a member of a {ps.type} set",
                        (*where, "members", role),
                        did_you_mean(role, list(ps.roles), f"members: {', '.join(ps.roles)}"),
                        at_key=True,
                    )
                )
        for role in ps.roles:
            if role not in ps.members:
                errors.append(
                    smap.issue(
                        f"missing member '{role}'", (*where, "members"), f"add `{role}: <body id>`"
                    )
                )
                continue
            body_id = ps.members[role]
            if not ref(body_id, (*where, "members", role)):
                continue
            if body_id == ps.carrier:
                errors.append(
                    smap.issue(
                        f"'{shorten(body_id)}' is both {role} and carrier",
                        (*where, "members", role),
                        "the carrier holds the planets' pins; it is not one of its set's gears",
                    )
                )
            if role.startswith("planet"):
                prior = planet_carrier.setdefault(body_id, ps.carrier)
                if prior != ps.carrier:
                    errors.append(
                        smap.issue(
                            f"planet '{shorten(body_id)}' sits on two carriers",
                            (*where, "members", role),
                            f"carriers '{shorten(prior)}' and '{shorten(ps.carrier)}'; a planet "
                            "turns on one carrier's pins",
                        )
                    )
        used = [ps.members.get(r) for r in ps.roles if r in ps.members]
        if len(set(used)) != len(used):
            errors.append(
                smap.issue(
                    "one body fills two roles",
                    (*where, "members"),
                    "each role of a set is a different body",
                )
            )
        geometry = _geometry_issues(ps, where, ps.roles, smap)
        errors += geometry
        if not geometry:
            errors += _ring_size(ps, where, smap)
        for name in ps.meshes:
            if name not in ps.mesh_layout:
                layout = list(ps.mesh_layout)
                errors.append(
                    smap.issue(
                        f"'{shorten(name)}' is not a mesh of a {ps.type} set",
                        (*where, "meshes", name),
                        did_you_mean(name, layout, f"meshes: {', '.join(layout)}"),
                        at_key=True,
                    )
                )
        for name in ps.mesh_layout:
            if name not in ps.meshes and t.mesh_defaults is None:
                errors.append(
                    smap.issue(
                        f"no properties for mesh '{name}'",
                        (*where, "meshes"),
                        f"give `meshes: {{{name}: {{stiffness: ...}}}}` or a top-level `mesh_defaults`",
                    )
                )
        if len(errors) == errors_before:
            sound_sets.append(i)

    for i, gp in enumerate(t.gear_pairs):
        where = ("gear_pairs", i)
        for j, g in enumerate(gp.gears):
            ref(g, (*where, "gears", j))
        if gp.gears[0] == gp.gears[1]:
            errors.append(smap.issue("a gear cannot mesh with itself", (*where, "gears")))
        geometry = _geometry_issues(gp, where, gp.gears, smap)
        errors += geometry
        if not geometry:
            errors += _internal_size(gp, where, smap)
        if gp.mesh is None and t.mesh_defaults is None:
            errors.append(
                smap.issue(
                    "no mesh properties", where, "give `mesh: {stiffness: ...}` or `mesh_defaults`"
                )
            )

    for name, items in (("shafts", t.shafts), ("links", t.links), ("clutches", t.clutches)):
        ground_ok = name in ("shafts", "links")
        for i, item in enumerate(items):
            a, b = item.between
            ok_a = ref(a, (name, i, "between", 0), ground_ok)
            ok_b = ref(b, (name, i, "between", 1), ground_ok)
            if ok_a and ok_b and a == b:
                errors.append(
                    smap.issue(
                        f"'{shorten(item.id)}' joins '{shorten(a)}' to itself",
                        (name, i, "between"),
                        "a clutch, link or shaft joins two different bodies; "
                        "use a brake to hold a body to ground",
                    )
                )
            elif a == GROUND and b == GROUND:
                errors.append(
                    smap.issue(
                        "joins ground to ground", (name, i, "between"), "name a body at one end"
                    )
                )
    for i, br in enumerate(t.brakes):
        ref(br.body, ("brakes", i, "body"))
    if errors:
        return errors, []

    errors += _planet_issues(t, smap)
    errors += _duplicate_issues(t, smap)
    if errors:
        return errors, []

    warnings: list[Issue] = []
    for i in sound_sets:
        warnings += ring_fit(t.planetary_sets[i], ("planetary_sets", i), smap)
    warnings += _arm_issues(t, smap, warn=True)
    warnings += _duplicate_mesh_warnings(t, smap)
    warnings += oddities(t, smap)
    return errors, warnings


# ------------------------------------------------------------------- planets


def _planet_uses(t: Transmission) -> dict[str, list[tuple[int, str]]]:
    """Planet body → the (set index, role) of every planet role it fills."""
    uses: dict[str, list[tuple[int, str]]] = {}
    for i, ps in enumerate(t.planetary_sets):
        for role, body in ps.members.items():
            if role.startswith("planet"):
                uses.setdefault(body, []).append((i, role))
    return uses


def _planet_issues(t: Transmission, smap: SourceMap) -> list[Issue]:
    """A planet is n bodies orbiting on one carrier, reached only by its sets' meshes."""
    errors: list[Issue] = []
    uses = _planet_uses(t)
    for i, b in enumerate(t.bodies):
        if b.kind == "planet" and b.id not in uses:
            errors.append(
                smap.issue(
                    f"planet '{shorten(b.id)}' is in no planetary set",
                    ("bodies", i, "kind"),
                    "name it as a planet in a set's `members`, or give it another `kind` "
                    "(sun, carrier, ring, shaft, other)",
                )
            )

    orbit = (
        "a planet orbits with its carrier, so only the meshes of its sets reach it; "
        "a stepped planet is one planet body in two sets on the same carrier"
    )

    def refuse(body: str, what: str, path: Where) -> None:
        if body in uses:
            errors.append(smap.issue(f"planet '{shorten(body)}' {what}", path, orbit))

    for i, ps in enumerate(t.planetary_sets):
        where = ("planetary_sets", i)
        refuse(ps.carrier, f"cannot be the carrier of set '{shorten(ps.id)}'", (*where, "carrier"))
        for role, body in ps.members.items():
            if not role.startswith("planet"):
                refuse(
                    body,
                    f"cannot be the {role} of set '{shorten(ps.id)}'",
                    (*where, "members", role),
                )
    refuse(t.input, "cannot be the input", ("input",))
    refuse(t.output, "cannot be the output", ("output",))
    for i, gp in enumerate(t.gear_pairs):
        for j, g in enumerate(gp.gears):
            refuse(g, "cannot be in a fixed-axis gear pair", ("gear_pairs", i, "gears", j))
    for name, items in (("shafts", t.shafts), ("links", t.links), ("clutches", t.clutches)):
        for i, item in enumerate(items):
            for j, body in enumerate(item.between):
                refuse(body, f"cannot be joined by a {name[:-1]}", (name, i, "between", j))
    for i, br in enumerate(t.brakes):
        refuse(br.body, "cannot be held by a brake", ("brakes", i, "body"))

    # one count per planet body: the graph makes it n bodies, the same n in every set
    for body, places in uses.items():
        first_set, _ = places[0]
        n0 = t.planetary_sets[first_set].planets
        for j, _ in places[1:]:
            ps = t.planetary_sets[j]
            if ps.planets != n0:
                prior = t.planetary_sets[first_set]
                errors.append(
                    smap.issue(
                        f"planet '{shorten(body)}' is {ps.planets} planets in set "
                        f"'{shorten(ps.id)}' but {n0} in set '{shorten(prior.id)}'",
                        ("planetary_sets", j, "planets"),
                        f"a planet body stands for n identical planets on one carrier: give "
                        f"both sets the same `planets` (set '{shorten(prior.id)}' at "
                        f"{_line(smap, ('planetary_sets', first_set, 'planets'))})",
                    )
                )
    errors += _arm_issues(t, smap, warn=False)
    return errors


def _arm(ps: PlanetarySet, role: str) -> float | None:
    """Distance [m] of a planet's axis from the central axis: sun + planet (pitch radii),
    or ring − planet for a double-pinion's outer planet; None without radii or module."""
    other, sign = _PLANET_ARM[(ps.type, role)]
    r_other, r_planet = pitch_radius(ps, other), pitch_radius(ps, role)
    if r_other is None or r_planet is None:
        return None
    return r_other + sign * r_planet


def _arm_text(ps: PlanetarySet, role: str, pitch: bool) -> str:
    """A planet's distance from the axis as the file gives it, e.g. 'sun + planet = 0.02 +
    0.015 = 0.035 m' (base radii) or 'module·(sun + planet)/2 = 0.002·(30 + 21)/2 = 0.051 m';
    ``pitch`` turns base radii into pitch radii, to compare them with teeth and module."""
    other, sign = _PLANET_ARM[(ps.type, role)]
    op = "+" if sign > 0 else "−"
    if ps.teeth is not None:
        zo, zp, m = ps.teeth[other], ps.teeth[role], ps.module or 0.0
        arm = m * (zo + sign * zp) / 2
        return f"module·({other} {op} {role})/2 = {m:g}·({zo} {op} {zp})/2 = {arm:.4g} m"
    ro, rp = ps.radii[other], ps.radii[role]  # type: ignore[index]
    if not pitch:
        return f"{other} {op} {role} = {ro:g} {op} {rp:g} = {ro + sign * rp:.4g} m"
    alpha = ps.pressure_angle
    arm = (ro + sign * rp) / math.cos(math.radians(alpha))
    return (
        f"({other} {op} {role})/cos {alpha:g}° = ({ro:g} {op} {rp:g})/cos {alpha:g}° = {arm:.4g} m"
    )


def _arm_issues(t: Transmission, smap: SourceMap, warn: bool) -> list[Issue]:
    """A planet body in several sets turns on one pin: its axis is as far from the centre
    in each. Its teeth may differ (a stepped planet), its distance may not: refused above
    ARM_REFUSE, warned above ARM_WARN (``warn`` picks which)."""
    out: list[Issue] = []
    for body, places in _planet_uses(t).items():
        i0, role0 = places[0]
        ps0 = t.planetary_sets[i0]
        a0 = _arm(ps0, role0)
        if a0 is None:
            continue
        for j, role in places[1:]:
            ps = t.planetary_sets[j]
            a = _arm(ps, role)
            if a is None:
                continue
            gap = abs(a - a0) / a0  # as the message states it
            # base radii as written when both sets give radii of one pressure angle
            pitch = not (ps.radii is not None and ps0.radii is not None)
            pitch = pitch or ps.pressure_angle != ps0.pressure_angle
            if gap <= (ARM_WARN if warn else ARM_REFUSE) or (warn and gap > ARM_REFUSE):
                continue
            out.append(
                smap.issue(
                    f"planet '{shorten(body)}' sits at {_arm_text(ps, role, pitch)} in set "
                    f"'{shorten(ps.id)}' but {_arm_text(ps0, role0, pitch)} in set "
                    f"'{shorten(ps0.id)}' ({100 * (a - a0) / a0:+.1f} %)",
                    ("planetary_sets", j, geometry_name(ps), role),
                    "one planet body turns on one pin of its carrier, so its distance from "
                    "the axis (sun + planet) is the same in every set; its teeth may differ "
                    "(a stepped planet). "
                    + (
                        "Check the values (profile shift can explain a small gap)"
                        if warn
                        else f"Beyond {100 * ARM_REFUSE:g} % no profile shift explains it: "
                        "check the radii, teeth and module, or use separate planet bodies"
                    ),
                )
            )
    return out


# ------------------------------------------------------------------- duplicates


def _set_meshes(t: Transmission) -> list[tuple[frozenset[str], str | None, str, Where]]:
    """Every mesh: its two gears, carrier (None: fixed axes), id and where it is written."""
    out = []
    for i, ps in enumerate(t.planetary_sets):
        for name, (ra, rb, _) in ps.mesh_layout.items():
            pair = frozenset((ps.members[ra], ps.members[rb]))
            out.append((pair, ps.carrier, f"{ps.id}.{name}", ("planetary_sets", i, "members", rb)))
    for i, gp in enumerate(t.gear_pairs):
        out.append((frozenset(gp.gears), None, gp.id, ("gear_pairs", i, "gears")))
    return out


def _duplicate_issues(t: Transmission, smap: SourceMap) -> list[Issue]:
    """A set or gear pair written twice would count its mesh stiffness twice."""
    errors: list[Issue] = []
    sets: dict[tuple[Any, ...], int] = {}
    for i, ps in enumerate(t.planetary_sets):
        key = (ps.type, ps.carrier, tuple(sorted(ps.members.items())))
        if key in sets:
            first = t.planetary_sets[sets[key]]
            errors.append(
                smap.issue(
                    f"set '{shorten(ps.id)}' repeats set '{shorten(first.id)}': the same carrier "
                    "and members",
                    ("planetary_sets", i, "members"),
                    "its meshes would count twice (twice the stiffness); remove one "
                    f"(set '{shorten(first.id)}' is at "
                    f"{_line(smap, ('planetary_sets', sets[key], 'members'))})",
                )
            )
        else:
            sets[key] = i
    pairs: dict[frozenset[str], int] = {}
    for i, gp in enumerate(t.gear_pairs):
        key = frozenset(gp.gears)
        if key in pairs:
            first = t.gear_pairs[pairs[key]]
            errors.append(
                smap.issue(
                    f"gear pair '{shorten(gp.id)}' repeats '{shorten(first.id)}': the same gears",
                    ("gear_pairs", i, "gears"),
                    "two gears mesh once; a second pair would double the mesh stiffness "
                    f"(pair '{shorten(first.id)}' is at "
                    f"{_line(smap, ('gear_pairs', pairs[key], 'gears'))})",
                )
            )
        else:
            pairs[key] = i
    return errors


def _duplicate_mesh_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """Two sets sharing two meshing members (e.g. sun and planet, each set with its own
    ring) hold the same mesh twice. A planet that meshes two rings can only be written so,
    hence a warning: the shared mesh's stiffness counts twice."""
    warnings: list[Issue] = []
    seen: dict[tuple[frozenset[str], str | None], str] = {}
    for pair, carrier, mesh_id, path in _set_meshes(t):
        key = (pair, carrier)
        if key in seen:
            a, b = sorted(pair)
            warnings.append(
                smap.issue(
                    f"mesh '{shorten(mesh_id)}' joins '{shorten(a)}' and '{shorten(b)}' as "
                    f"'{shorten(seen[key])}' does: its stiffness counts twice",
                    path,
                    "if the planet really meshes one sun and two rings, halve the shared "
                    "mesh's stiffness in each set; otherwise check the members",
                )
            )
        else:
            seen[key] = mesh_id
    return warnings

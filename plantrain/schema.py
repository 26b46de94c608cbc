"""The transmission file format: pydantic models plus cross-reference and physical checks.

SI units everywhere: inertia kg·m², radius and backlash m, mesh stiffness N/m, mesh
damping N·s/m, shaft stiffness N·m/rad, shaft damping N·m·s/rad. ``docs/yaml.md`` is the
reference for every field.
"""

from __future__ import annotations

import difflib
import math
import re
from types import UnionType
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, model_validator

from .errors import ConfigError, Issue
from .io import SourceMap

GROUND = "ground"

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Id = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z_][A-Za-z0-9_.\-]*$")]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Body(_Model):
    """A rigid rotating member; its coordinate is its absolute rotation angle."""

    id: Id
    kind: Literal["sun", "planet", "carrier", "ring", "shaft", "other"]
    inertia: Positive = Field(
        description="polar moment of inertia about its own axis [kg·m²]; for a planet, of one planet"
    )
    note: str | None = None


class Mesh(_Model):
    """Properties of one gear mesh (per planet for planetary meshes)."""

    stiffness: Positive = Field(description="mesh stiffness along the line of action [N/m]")
    damping: NonNegative = Field(0.0, description="mesh damping [N·s/m]")
    backlash: NonNegative = Field(
        0.0, description="half dead band b [m] along the line of action: no force for |δ| ≤ b"
    )


class _Geared(_Model):
    """Shared gear geometry: base radii, or tooth counts with a module."""

    radii: dict[str, Positive] | None = Field(None, description="base radius per member [m]")
    teeth: dict[str, Annotated[int, Field(gt=0)]] | None = None
    module: Positive | None = Field(None, description="normal module [m] (with teeth)")
    pressure_angle: Annotated[float, Field(gt=0, lt=45)] = Field(
        20.0, description="pressure angle [deg] (with teeth): base radius = m·z·cos(α)/2"
    )

    @model_validator(mode="after")
    def _one_geometry(self) -> _Geared:
        if (self.radii is None) == (self.teeth is None):
            raise ValueError("give exactly one of `radii` (base radii in m) or `teeth`")
        return self


SET_ROLES: dict[str, tuple[str, ...]] = {
    "simple": ("sun", "planet", "ring"),
    "double-pinion": ("sun", "planet_inner", "planet_outer", "ring"),
    "ravigneaux": ("sun_short", "sun_long", "planet_short", "planet_long", "ring"),
}

# mesh name -> (first member role, second member role, internal?)
SET_MESHES: dict[str, dict[str, tuple[str, str, bool]]] = {
    "simple": {
        "sun_planet": ("sun", "planet", False),
        "ring_planet": ("ring", "planet", True),
    },
    "double-pinion": {
        "sun_planet": ("sun", "planet_inner", False),
        "planet_planet": ("planet_inner", "planet_outer", False),
        "ring_planet": ("ring", "planet_outer", True),
    },
    "ravigneaux": {
        "sun_short": ("sun_short", "planet_short", False),
        "planet_planet": ("planet_short", "planet_long", False),
        "sun_long": ("sun_long", "planet_long", False),
        "ring_planet": ("ring", "planet_long", True),
    },
}


class PlanetarySet(_Geared):
    """A planetary gear set: central gears and planets on one carrier."""

    id: Id
    type: Literal["simple", "double-pinion", "ravigneaux"] = "simple"
    carrier: Id
    members: dict[str, Id] = Field(description="role -> body id (roles depend on `type`)")
    planets: Annotated[int, Field(ge=1)] = Field(
        description="number n of planets (of each kind), lumped into one coordinate"
    )
    meshes: dict[str, Mesh] = Field(default_factory=dict)
    note: str | None = None

    @property
    def roles(self) -> tuple[str, ...]:
        return SET_ROLES[self.type]

    @property
    def mesh_layout(self) -> dict[str, tuple[str, str, bool]]:
        return SET_MESHES[self.type]


class GearPair(_Geared):
    """Two gears on fixed axes (ground-mounted), external or internal."""

    id: Id
    gears: tuple[Id, Id]
    type: Literal["external", "internal"] = "external"
    mesh: Mesh | None = None
    note: str | None = None


class Shaft(_Model):
    """A torsional spring and damper between two bodies, or between a body and ground."""

    id: Id
    between: tuple[Id, Id]
    stiffness: Positive = Field(description="torsional stiffness [N·m/rad]")
    damping: NonNegative = Field(0.0, description="torsional damping [N·m·s/rad]")
    note: str | None = None


class Link(_Model):
    """A permanent rigid connection between two bodies."""

    id: Id
    between: tuple[Id, Id]
    note: str | None = None


class Clutch(_Model):
    """A shift element that, engaged, joins two bodies."""

    id: Id
    between: tuple[Id, Id]
    note: str | None = None


class Brake(_Model):
    """A shift element that, engaged, holds a body to ground."""

    id: Id
    body: Id
    note: str | None = None


class Transmission(_Model):
    """A whole transmission as written in its YAML file."""

    title: str
    citation: str | None = None
    notes: str | list[str] | None = None
    input: Id
    output: Id
    bodies: list[Body] = Field(min_length=1)
    planetary_sets: list[PlanetarySet] = Field(default_factory=list)
    gear_pairs: list[GearPair] = Field(default_factory=list)
    mesh_defaults: Mesh | None = Field(
        None, description="mesh properties used where a set or pair gives none"
    )
    shafts: list[Shaft] = Field(default_factory=list)
    links: list[Link] = Field(default_factory=list)
    clutches: list[Clutch] = Field(default_factory=list)
    brakes: list[Brake] = Field(default_factory=list)

    _source: str = PrivateAttr(default="<input>")
    _warnings: list[Issue] = PrivateAttr(default_factory=list)

    @property
    def source(self) -> str:
        return self._source

    @property
    def warnings(self) -> list[Issue]:
        """Physical oddities worth a look that do not stop the analysis."""
        return list(self._warnings)

    @property
    def elements(self) -> list[Clutch | Brake]:
        """Shift elements (clutches, then brakes), in file order."""
        return [*self.clutches, *self.brakes]

    @property
    def element_ids(self) -> list[str]:
        return [e.id for e in self.elements]

    @property
    def body_ids(self) -> list[str]:
        return [b.id for b in self.bodies]


# --------------------------------------------------------------------------- parsing


def _data_path(data: Any, loc: tuple[Any, ...]) -> tuple[str | int, ...]:
    """Drop the parts of a pydantic error location that are not in the user's data."""
    out: list[str | int] = []
    node = data
    for k, part in enumerate(loc):
        if isinstance(node, dict) and part in node:
            out.append(part)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            out.append(part)
            node = node[part]
        elif (
            isinstance(node, dict)
            and part == node.get("type")
            and (k < len(loc) - 1 or node is not data)
        ):
            continue  # the tag of a union member (torques, loads): not a key of the data
        elif isinstance(node, dict) and not isinstance(part, int):
            # a missing or extra key: name it, then stop walking
            out.append(part)
            node = None
        elif isinstance(node, (list, tuple)) and isinstance(part, int):
            out.append(part)
            node = None
    return tuple(out)


def _close(word: str, options: list[str]) -> str | None:
    match = difflib.get_close_matches(word, options, n=3, cutoff=0.5)
    return ", ".join(f"'{m}'" for m in match) if match else None


def _model_at(root: type[BaseModel], data: Any, path: tuple[str | int, ...]):
    """The model whose fields the key at ``path`` is one of: the field types followed down
    from ``root`` (lists, mappings, optionals, and unions told apart by their ``type``)."""
    kind: Any = root
    node = data
    for key in path[:-1]:
        node = node[key] if isinstance(node, (dict, list)) else None
        kind = _unwrap(kind, node)
        if isinstance(kind, type) and issubclass(kind, BaseModel) and isinstance(key, str):
            field = kind.model_fields.get(key)
            if field is None:
                return None
            kind = field.annotation
        elif get_origin(kind) in (list, tuple, dict):
            kind = get_args(kind)[-1]
        else:
            return None
    kind = _unwrap(kind, node)
    return kind if isinstance(kind, type) and issubclass(kind, BaseModel) else None


def _unwrap(kind: Any, node: Any) -> Any:
    """Annotated and Optional away; a union of models picked by the data's ``type``."""
    while True:
        origin = get_origin(kind)
        if origin is Annotated:
            kind = get_args(kind)[0]
        elif origin in (Union, UnionType):
            options = [a for a in get_args(kind) if a is not type(None)]
            if len(options) == 1:
                kind = options[0]
                continue
            tag = node.get("type") if isinstance(node, dict) else None
            for option in options:
                field = getattr(option, "model_fields", {}).get("type")
                if field is not None and tag in get_args(field.annotation):
                    return option
            return None
        else:
            return kind


def _hint_for(
    err: dict[str, Any], path: tuple[str | int, ...], root: type[BaseModel], data: Any
) -> str | None:
    kind = err["type"]
    if not path:
        return None
    if kind == "extra_forbidden":
        model = _model_at(root, data, path)
        if model is None:
            return None
        fields = list(model.model_fields)
        close = _close(str(path[-1]), fields)
        allowed = ", ".join(fields)
        return (f"did you mean {close}? " if close else "") + f"allowed fields: {allowed}"
    if kind == "missing":
        doc = "docs/yaml.md" if root is Transmission else "docs/simulation.md"
        return f"add `{path[-1]}:` here (see {doc})"
    if kind in ("greater_than", "greater_than_equal"):
        return "inertias, radii, stiffnesses and counts must be positive; damping and backlash ≥ 0"
    if kind in ("float_parsing", "float_type", "int_parsing", "int_type", "int_from_float"):
        return "write a plain number in SI units, e.g. 2.56e8"
    if kind == "string_pattern_mismatch":
        return "ids start with a letter or _ and hold letters, digits, _ . -"
    if kind == "literal_error":
        options = re.findall(r"'([^']*)'", str(err.get("ctx", {}).get("expected", "")))
        close = _close(str(err.get("input")), options)
        return f"did you mean {close}?" if close else None
    return None


def _pydantic_issues(
    exc: ValidationError, data: Any, smap: SourceMap, root: type[BaseModel] | None = None
) -> list[Issue]:
    """pydantic's errors as Issues at the user's lines; ``root`` is the model validated
    (a Transmission unless given), for the fields an unknown key could have meant."""
    root = root or Transmission
    errs = [(err, _data_path(data, tuple(err["loc"]))) for err in exc.errors()]
    # a misspelt field is both an unknown key and a missing one: report it once, as unknown
    extra = {(p[:-1], str(p[-1])) for e, p in errs if e["type"] == "extra_forbidden" and p}
    issues = []
    for err, path in errs:
        if (
            err["type"] == "missing"
            and path
            and any(o == path[:-1] and _close(str(path[-1]), [w]) for o, w in extra)
        ):
            continue
        msg = err["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        if err["type"] == "extra_forbidden" and path:
            msg = f"unknown field '{path[-1]}'"
        issues.append(
            smap.issue(
                msg, path, _hint_for(err, path, root, data), at_key=err["type"] == "extra_forbidden"
            )
        )
    return issues


def _geometry_issues(part: _Geared, where: tuple[str | int, ...], roles, smap: SourceMap):
    issues = []
    geo = part.radii if part.radii is not None else part.teeth
    name = "radii" if part.radii is not None else "teeth"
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
            close = _close(role, list(roles))
            issues.append(
                smap.issue(
                    f"'{role}' is not a member here",
                    (*where, name, role),
                    (f"did you mean {close}? " if close else "") + f"members: {', '.join(roles)}",
                    at_key=True,
                )
            )
    return issues


def check(t: Transmission, smap: SourceMap) -> tuple[list[Issue], list[Issue]]:
    """Cross-reference and physical checks: (errors, warnings)."""
    errors: list[Issue] = []
    warnings: list[Issue] = []
    body_ids = t.body_ids
    known = set(body_ids)

    # duplicate ids, over bodies and elements together: `--engage ID` must be unambiguous
    seen: dict[str, tuple[str | int, ...]] = {}
    groups = [("bodies", t.bodies), ("planetary_sets", t.planetary_sets)]
    groups += [("gear_pairs", t.gear_pairs), ("shafts", t.shafts), ("links", t.links)]
    groups += [("clutches", t.clutches), ("brakes", t.brakes)]
    for name, items in groups:
        for i, item in enumerate(items):
            path = (name, i, "id")
            if item.id == GROUND:
                errors.append(smap.issue("'ground' is reserved", path, "pick another id"))
            elif item.id in seen:
                line, _ = smap.locate(seen[item.id])
                errors.append(
                    smap.issue(
                        f"id '{item.id}' is used twice",
                        path,
                        f"first used at line {line} ({'.'.join(map(str, seen[item.id][:1]))}); "
                        "every body and element needs its own id",
                    )
                )
            else:
                seen[item.id] = path

    def ref(body_id: str, path: tuple[str | int, ...], ground_ok: bool = False) -> bool:
        if body_id in known or (ground_ok and body_id == GROUND):
            return True
        close = _close(body_id, body_ids + ([GROUND] if ground_ok else []))
        errors.append(
            smap.issue(
                f"unknown body '{body_id}'",
                path,
                f"did you mean {close}?" if close else "declare it under `bodies`",
            )
        )
        return False

    ref(t.input, ("input",))
    ref(t.output, ("output",))
    if t.input == t.output:
        errors.append(smap.issue("input and output are the same body", ("output",)))

    planet_carrier: dict[str, str] = {}
    for i, ps in enumerate(t.planetary_sets):
        where = ("planetary_sets", i)
        errors_before = len(errors)
        ref(ps.carrier, (*where, "carrier"))
        for role in ps.members:
            if role not in ps.roles:
                close = _close(role, list(ps.roles))
                errors.append(
                    smap.issue(
                        f"'{role}' is not a member of a {ps.type} set",
                        (*where, "members", role),
                        (f"did you mean {close}? " if close else "")
                        + f"members: {', '.join(ps.roles)}",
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
                    smap.issue(f"'{body_id}' is both {role} and carrier", (*where, "members", role))
                )
            if role.startswith("planet"):
                prior = planet_carrier.setdefault(body_id, ps.carrier)
                if prior != ps.carrier:
                    errors.append(
                        smap.issue(
                            f"planet '{body_id}' sits on two carriers", (*where, "members", role)
                        )
                    )
        used = [ps.members.get(r) for r in ps.roles if r in ps.members]
        if len(set(used)) != len(used):
            errors.append(smap.issue("one body fills two roles", (*where, "members")))
        errors += _geometry_issues(ps, where, ps.roles, smap)
        for name in ps.meshes:
            if name not in ps.mesh_layout:
                close = _close(name, list(ps.mesh_layout))
                errors.append(
                    smap.issue(
                        f"'{name}' is not a mesh of a {ps.type} set",
                        (*where, "meshes", name),
                        (f"did you mean {close}? " if close else "")
                        + f"meshes: {', '.join(ps.mesh_layout)}",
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
            warnings += _ring_fit(ps, where, smap)

    for i, gp in enumerate(t.gear_pairs):
        where = ("gear_pairs", i)
        for j, g in enumerate(gp.gears):
            ref(g, (*where, "gears", j))
        if gp.gears[0] == gp.gears[1]:
            errors.append(smap.issue("a gear cannot mesh with itself", (*where, "gears")))
        errors += _geometry_issues(gp, where, gp.gears, smap)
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
                        f"'{item.id}' joins '{a}' to itself",
                        (name, i, "between"),
                        "a clutch, link or shaft joins two different bodies; "
                        "use a brake to hold a body to ground",
                    )
                )
            elif a == GROUND and b == GROUND:
                errors.append(smap.issue("joins ground to ground", (name, i, "between")))
    for i, br in enumerate(t.brakes):
        ref(br.body, ("brakes", i, "body"))
    return errors, warnings


def _ring_fit(ps: PlanetarySet, where, smap: SourceMap) -> list[Issue]:
    """Coaxiality of sun, planet and ring: r_ring ≈ r_sun + 2·r_planet."""
    if ps.type == "simple":
        sun, planet = "sun", "planet"
    elif ps.type == "ravigneaux":
        sun, planet = "sun_long", "planet_long"
    else:
        return []
    geo = ps.teeth if ps.teeth is not None else ps.radii
    rs, rp, rr = geo[sun], geo[planet], geo["ring"]
    expected = rs + 2 * rp
    if math.isclose(rr, expected, rel_tol=0.02):
        return []
    unit = "teeth" if ps.teeth is not None else "m"
    return [
        smap.issue(
            f"ring {rr:g} {unit} differs from {sun} + 2·{planet} = {rs:g} + 2·{rp:g} = "
            f"{expected:g} {unit} by {100 * (rr - expected) / expected:+.1f} %",
            (*where, "teeth" if ps.teeth is not None else "radii", "ring"),
            "planets of equal module fit only when the ring equals sun + 2·planet; "
            "check the values (profile shift or unequal modules can explain a small gap)",
        )
    ]


def parse_transmission(data: Any, smap: SourceMap) -> Transmission:
    """Validate plain YAML data into a :class:`Transmission`, or raise :class:`ConfigError`."""
    if not isinstance(data, dict):
        raise ConfigError(
            [
                smap.issue(
                    "a transmission file is a mapping of fields", (), "start with `title: ...`"
                )
            ]
        )
    try:
        t = Transmission.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_pydantic_issues(exc, data, smap)) from None
    errors, warnings = check(t, smap)
    if errors:
        raise ConfigError(errors)
    t._source = smap.file
    t._warnings = warnings
    return t

"""The transmission file format: pydantic models plus cross-reference and physical checks.

SI units everywhere: inertia kg·m², radius and backlash m, mesh stiffness N/m, mesh
damping N·s/m, shaft stiffness N·m/rad, shaft damping N·m·s/rad. ``docs/yaml.md`` is the
reference for every field.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
from dataclasses import dataclass
from types import UnionType
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    StrictFloat,
    StrictInt,
    ValidationError,
    model_validator,
)

from .errors import ConfigError, Issue, shorten
from .io import SourceMap

GROUND = "ground"

# Strict: YAML's `true` is not 1.0 and a quoted "2.5" is a text; an int is a fine float.
Positive = Annotated[StrictFloat, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[StrictFloat, Field(ge=0, allow_inf_nan=False)]
#: tooth counts outside this range are typing mistakes, not gears (check() refuses them)
TEETH_MIN, TEETH_MAX = 5, 1000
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
    teeth: dict[str, StrictInt] | None = Field(
        None, description=f"tooth count per member, {TEETH_MIN} to {TEETH_MAX}"
    )
    module: Positive | None = Field(None, description="normal module [m] (with teeth)")
    pressure_angle: Annotated[StrictFloat, Field(gt=0, lt=45)] = Field(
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
    planets: Annotated[StrictInt, Field(ge=1)] = Field(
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
    # where each field was written, so later stages can point at the user's line
    _smap: SourceMap | None = PrivateAttr(default=None)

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


def _close(word: str, options: list[str]) -> str | None:
    match = difflib.get_close_matches(str(word)[:100], options, n=3, cutoff=0.5)
    return ", ".join(f"'{m}'" for m in match) if match else None


def _strip(kind: Any) -> tuple[Any, str | None]:
    """Annotated and Optional away; the discriminator field of a tagged union, if any."""
    disc = None
    while True:
        origin = get_origin(kind)
        if origin is Annotated:
            args = get_args(kind)
            for meta in args[1:]:
                if isinstance(getattr(meta, "discriminator", None), str):
                    disc = meta.discriminator
            kind = args[0]
        elif origin in (Union, UnionType):
            options = [a for a in get_args(kind) if a is not type(None)]
            if len(options) != 1:
                return kind, disc
            kind = options[0]
        else:
            return kind, disc


def _options(kind: Any) -> tuple[Any, ...] | None:
    """The branches of a union of two or more types (None does not count), else None."""
    if get_origin(kind) in (Union, UnionType):
        options = tuple(a for a in get_args(kind) if a is not type(None))
        return options if len(options) > 1 else None
    return None


def _is_model(kind: Any) -> bool:
    return isinstance(kind, type) and issubclass(kind, BaseModel)


def _tags(option: Any, disc: str) -> tuple[str, ...]:
    field = _strip(option)[0].model_fields.get(disc) if _is_model(_strip(option)[0]) else None
    return tuple(str(a) for a in get_args(field.annotation)) if field is not None else ()


def _child(kind: Any, part: Any) -> Any:
    """The type of ``part`` (a field name, list index or mapping key) inside ``kind``."""
    if _is_model(kind):
        field = kind.model_fields.get(part) if isinstance(part, str) else None
        return field.annotation if field is not None else None
    origin, args = get_origin(kind), get_args(kind)
    if origin is list and args:
        return args[0]
    if origin is tuple and args:
        if len(args) == 2 and args[1] is Ellipsis:
            return args[0]
        return args[part] if isinstance(part, int) and 0 <= part < len(args) else None
    if origin is dict and len(args) == 2:
        return args[1]
    return None


@dataclass(frozen=True)
class _UnionStep:
    """A union an error location passed through: where, its branches, the branch taken."""

    prefix: tuple[Any, ...]  # pydantic's location up to the union
    path: tuple[str | int, ...]  # the same place in the user's data
    options: tuple[Any, ...]
    discriminator: str | None
    label: Any  # pydantic's name of the branch (a tag, or e.g. 'list[str]'); None: at the union


@dataclass(frozen=True)
class _Walk:
    path: tuple[str | int, ...]
    unions: tuple[_UnionStep, ...]
    parent: Any  # the type the last key of ``path`` belongs to
    in_key: bool = False  # the error is in a mapping's key, not its value


def _walk(root: Any, loc: tuple[Any, ...], labels: dict[tuple[Any, ...], list[Any]]) -> _Walk:
    """Follow a pydantic error location down the model's types: the user's field path
    without pydantic's own parts (union branch names such as ``list[str]`` or a ``type``
    tag, ``[key]``), and the unions passed on the way. ``labels`` lists, per location
    prefix, the branch names the errors use there, in branch order."""
    kind: Any = root
    path: list[str | int] = []
    unions: list[_UnionStep] = []
    parent: Any = None
    in_key = False
    k = 0
    while True:
        kind, disc = _strip(kind)
        options = _options(kind)
        if options is not None:
            label = loc[k] if k < len(loc) else None
            unions.append(_UnionStep(loc[:k], tuple(path), options, disc, label))
            if label is None:
                break
            if disc is not None:
                kind = next((o for o in options if str(label) in _tags(o, disc)), None)
            else:
                seen = labels.get(loc[:k], [])
                i = seen.index(label) if label in seen else len(options)
                kind = options[i] if i < len(options) else None
            k += 1
            continue
        if k >= len(loc):
            break
        part = loc[k]
        k += 1
        if part == "[key]":
            in_key = True  # an error in a mapping's key: the key itself is already the path
            continue
        parent = kind
        kind = _child(kind, part)
        path.append(part)
    return _Walk(tuple(path), tuple(unions), parent, in_key)


def _branch_labels(locs: list[tuple[Any, ...]]) -> dict[tuple[Any, ...], list[Any]]:
    """For every location prefix, the distinct next parts in order of first appearance."""
    out: dict[tuple[Any, ...], list[Any]] = {}
    for loc in locs:
        for n in range(len(loc)):
            seen = out.setdefault(loc[:n], [])
            if loc[n] not in seen:
                seen.append(loc[n])
    return out


def _fitting_branch(step: _UnionStep, locs: list[tuple[Any, ...]]) -> Any:
    """Of a failed union of plain branches, the one branch that got inside the data (its
    errors lie deeper than the branch itself), or None when none or several did."""
    n = len(step.prefix)
    deep = {loc[n] for loc in locs if loc[:n] == step.prefix and len(loc) > n + 1}
    return next(iter(deep)) if len(deep) == 1 else None


def _describe(kind: Any, plural: bool = False) -> str:
    """A type in the user's words: ``str | list[str]`` is 'a text or a list of texts'."""
    kind, _ = _strip(kind)
    options = _options(kind)
    if options is not None:
        return " or ".join(_describe(o, plural) for o in options)
    origin, args = get_origin(kind), get_args(kind)
    if origin is Literal:
        return "one of " + ", ".join(str(a) for a in args)
    if origin in (list, tuple):
        inner = _describe(args[0], plural=True) if args else "values"
        return ("lists of " if plural else "a list of ") + inner
    if origin is dict or _is_model(kind):
        return "mappings" if plural else "a mapping"
    words = {str: ("a text", "texts"), bool: ("true or false", "true or false")}
    words |= {int: ("a whole number", "whole numbers"), float: ("a number", "numbers")}
    single, many = words.get(kind, ("a value", "values"))
    return many if plural else single


def _what(value: Any) -> str:
    """What the user wrote, in a few words."""
    if isinstance(value, dict):
        return "a mapping (`key: value` entries)"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if value is None:
        return "nothing (an empty value)"
    if isinstance(value, (int, float)):
        return f"the number {shorten(value)}"
    return f"the text {shorten(repr(value))}"


def _value_at(data: Any, path: tuple[str | int, ...]) -> Any:
    node = data
    for part in path:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            return None
    return node


def _doc(root: Any) -> str:
    return "docs/yaml.md" if root is Transmission else "docs/simulation.md"


def _union_issue(step: _UnionStep, err: dict[str, Any], data: Any, smap: SourceMap, root) -> Issue:
    """One issue for a whole union: what may be written there."""
    value = _value_at(data, step.path)
    if step.discriminator is None:
        return smap.issue(
            f"write {_describe(Union[step.options])}",  # noqa: UP007 (a runtime union)
            step.path,
            f"found {_what(value)}",
        )
    tags = [t for o in step.options for t in _tags(o, step.discriminator)]
    give = f"give `{step.discriminator}:` one of {', '.join(tags)}"
    if isinstance(value, dict) and step.discriminator in value:
        tag = value[step.discriminator]
        close = _close(str(tag), tags)
        return smap.issue(
            f"unknown {step.discriminator} {shorten(repr(tag))}: {give}",
            (*step.path, step.discriminator),
            (f"did you mean {close}? " if close else "") + f"see {_doc(root)}",
        )
    if isinstance(value, dict):
        return smap.issue(
            give, step.path, f"each entry says what it is by its `type:`; see {_doc(root)}"
        )
    return smap.issue(
        f"write a mapping with `{step.discriminator}:` one of {', '.join(tags)}",
        step.path,
        f"found {_what(value)}",
    )


_INT_ERRORS = ("int_type", "int_parsing", "int_from_float", "int_parsing_size")
_FLOAT_ERRORS = ("float_type", "float_parsing")


def _count_message(path: tuple[str | int, ...], value: Any) -> tuple[str, str]:
    """Message and hint for a count (teeth, planets) that is not a plain whole number."""
    if "teeth" in path:
        message = "give a whole number of teeth, e.g. 30"
    elif path and path[-1] == "planets":
        message = "give a whole number of planets, e.g. 3"
    else:
        message = "give a whole number, e.g. 10"
    if isinstance(value, bool):
        hint = f"`{str(value).lower()}` is a yes/no value, not a count"
    elif isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        hint = f"write {int(value)}, without the decimal point"
    elif isinstance(value, float):
        hint = "a count has no fraction"
    elif isinstance(value, str) and re.fullmatch(r"[-+]?\d{1,15}", value.strip()):
        hint = f"write {value.strip()} without quotes: quoted, it is a text"
    else:
        hint = f"found {_what(value)}"
    return message, hint


def _hint_for(err: dict[str, Any], walk: _Walk, root: type[BaseModel]) -> str | None:
    kind = err["type"]
    path = walk.path
    if not path:
        return None
    if kind == "extra_forbidden":
        if not _is_model(walk.parent):
            return None
        fields = list(walk.parent.model_fields)
        close = _close(str(path[-1]), fields)
        allowed = ", ".join(fields)
        return (f"did you mean {close}? " if close else "") + f"allowed fields: {allowed}"
    if kind == "missing":
        return f"add `{shorten(path[-1])}:` here (see {_doc(root)})"
    if kind in ("greater_than", "greater_than_equal"):
        return "inertias, radii, stiffnesses and counts must be positive; damping and backlash ≥ 0"
    if kind in _FLOAT_ERRORS:
        if isinstance(err.get("input"), bool):
            return f"`{str(err['input']).lower()}` is a yes/no value; write a number, e.g. 2.56e8"
        if isinstance(err.get("input"), str) and _is_number(err["input"]):
            return "write the number without quotes: quoted, it is a text"
        return "write a plain number in SI units, e.g. 2.56e8"
    if kind == "finite_number":
        return "write a finite number in SI units: `.inf` and `.nan` are not values"
    if kind == "string_pattern_mismatch":
        return "ids start with a letter or _ and hold letters, digits, _ . -"
    if kind == "literal_error":
        options = re.findall(r"'([^']*)'", str(err.get("ctx", {}).get("expected", "")))
        close = _close(str(err.get("input")), options)
        return f"did you mean {close}?" if close else None
    return None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _message(err: dict[str, Any]) -> str:
    """pydantic's message without its prefix, and without a long echo of the input."""
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    value = err.get("input")
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        for text in {str(value), repr(value)}:
            if len(text) > 40 and text in msg:
                msg = msg.replace(text, shorten(text))
    return shorten(msg, 300)


def _tidy(issue: Issue) -> Issue:
    """A path part longer than 40 characters (a key the user mistyped at length) shortened,
    so no message repeats a user's text whole."""
    if any(isinstance(p, str) and len(p) > 40 for p in issue.path):
        path = tuple(shorten(p) if isinstance(p, str) else p for p in issue.path)
        return dataclasses.replace(issue, path=path)
    return issue


def _pydantic_issues(
    exc: ValidationError, data: Any, smap: SourceMap, root: type[BaseModel] | None = None
) -> list[Issue]:
    """pydantic's errors as Issues at the user's lines; ``root`` is the model validated
    (a Transmission unless given), for the fields an unknown key could have meant.

    A union's branches are not the user's concern: when no branch fits, one issue says
    what may be written there; when one branch got inside the data (a list for a text or
    list), only its errors are kept, without pydantic's branch names in the path."""
    root = root or Transmission
    raw = exc.errors()
    locs = [tuple(err["loc"]) for err in raw]
    labels = _branch_labels(locs)
    walks = [_walk(root, loc, labels) for loc in locs]
    paths = [w.path for w in walks]
    # a misspelt field is both an unknown key and a missing one: report it once, as unknown
    extra = {
        (p[:-1], str(p[-1])) for e, p in zip(raw, paths) if e["type"] == "extra_forbidden" and p
    }
    issues: list[Issue] = []
    done: set[tuple[Any, ...]] = set()
    for err, walk in zip(raw, walks):
        path = walk.path
        skip = False
        for step in walk.unions:
            if step.discriminator is not None and step.label is not None:
                continue  # the branch its `type` names: its own errors are the user's
            if step.discriminator is None and step.label is not None:
                chosen = _fitting_branch(step, locs)
                if chosen is not None:
                    skip = step.label != chosen
                    if skip:
                        break
                    continue
            skip = True
            if step.prefix not in done:
                done.add(step.prefix)
                issues.append(_union_issue(step, err, data, smap, root))
            break
        if skip:
            continue
        if (
            err["type"] == "missing"
            and path
            and any(o == path[:-1] and _close(str(path[-1]), [w]) for o, w in extra)
        ):
            continue
        msg, hint = _message(err), _hint_for(err, walk, root)
        if err["type"] in _INT_ERRORS:
            msg, hint = _count_message(path, err.get("input"))
        elif err["type"] == "string_pattern_mismatch":
            msg = f"{shorten(repr(err.get('input')))} is not a valid id"
        elif err["type"] == "string_type":
            msg, hint = "write a text", f"found {_what(err.get('input'))}"
            if isinstance(err.get("input"), dict):
                hint += "; a text holding `: ` needs quotes"
        elif err["type"] == "extra_forbidden" and path:
            msg = f"unknown field '{shorten(path[-1])}'"
        at_key = err["type"] == "extra_forbidden" or walk.in_key
        issues.append(_tidy(smap.issue(msg, path, hint, at_key=at_key)))
    return issues


# --------------------------------------------------------------------------- checks

Where = tuple[str | int, ...]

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
#: backlash above this fraction of the smaller base radius of its mesh is warned
BACKLASH_WARN = 0.01


def _role_kind(role: str) -> str:
    """The body kind a set role asks for: sun_long → sun, planet_outer → planet."""
    return "sun" if role.startswith("sun") else "planet" if role.startswith("planet") else role


def _geo_name(part: _Geared) -> str:
    return "radii" if part.radii is not None else "teeth"


def _geo(part: _Geared) -> dict[str, Any]:
    return part.radii if part.radii is not None else part.teeth  # type: ignore[return-value]


def _pitch(part: _Geared, key: str) -> float | None:
    """Pitch radius [m] (base radius / cos α), or None for teeth without a module."""
    cos = math.cos(math.radians(part.pressure_angle))
    if part.radii is not None:
        return part.radii[key] / cos
    return None if part.module is None else part.module * part.teeth[key] / 2


def _base(part: _Geared, key: str) -> float | None:
    """Base radius [m] as the matrices use it, or None for teeth without a module."""
    if part.radii is not None:
        return part.radii[key]
    pitch = _pitch(part, key)
    return None if pitch is None else pitch * math.cos(math.radians(part.pressure_angle))


def _size_word(part: _Geared, key: str) -> str:
    value = _geo(part)[key]
    return f"{value} teeth" if part.radii is None else f"radius {value:g} m"


def _line(smap: SourceMap, path: Where) -> str:
    line, _ = smap.locate(path)
    return f"line {line}" if line is not None else "above"


def _geometry_issues(part: _Geared, where: Where, roles, smap: SourceMap) -> list[Issue]:
    issues = []
    geo = _geo(part)
    name = _geo_name(part)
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
                    f"'{shorten(role)}' is not a member here",
                    (*where, name, role),
                    (f"did you mean {close}? " if close else "") + f"members: {', '.join(roles)}",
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
    geo = _geo(ps)
    for role in ps.roles:
        if role != "ring" and geo["ring"] <= geo[role]:
            return [
                smap.issue(
                    f"the ring ({_size_word(ps, 'ring')}) is no larger than the {role} "
                    f"({_size_word(ps, role)})",
                    (*where, _geo_name(ps), "ring"),
                    "an internal ring gear surrounds the sun and the planets, so it has more "
                    "teeth (a larger radius) than each; are two members swapped?",
                )
            ]
    return []


def _internal_size(gp: GearPair, where: Where, smap: SourceMap) -> list[Issue]:
    a, b = gp.gears
    if gp.type != "internal" or a == b or _geo(gp)[b] > _geo(gp)[a]:
        return []
    return [
        smap.issue(
            f"the internal gear '{shorten(b)}' ({_size_word(gp, b)}) is no larger than "
            f"'{shorten(a)}' "
            f"({_size_word(gp, a)})",
            (*where, _geo_name(gp), b),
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
        close = _close(body_id, body_ids + ([GROUND] if ground_ok else []))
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
                close = _close(role, list(ps.roles))
                errors.append(
                    smap.issue(
                        f"'{shorten(role)}' is not a member of a {ps.type} set",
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
                close = _close(name, list(ps.mesh_layout))
                errors.append(
                    smap.issue(
                        f"'{shorten(name)}' is not a mesh of a {ps.type} set",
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
        warnings += _ring_fit(t.planetary_sets[i], ("planetary_sets", i), smap)
    warnings += _arm_issues(t, smap, warn=True)
    warnings += _duplicate_mesh_warnings(t, smap)
    warnings += _ground_warnings(t, smap)
    warnings += _twin_element_warnings(t, smap)
    warnings += _loose_body_warnings(t, smap)
    warnings += _kind_warnings(t, smap)
    warnings += _backlash_warnings(t, smap)
    warnings += _module_warnings(t, smap)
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
    r_other, r_planet = _pitch(ps, other), _pitch(ps, role)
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
                    ("planetary_sets", j, _geo_name(ps), role),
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


# ------------------------------------------------------------------- warnings


def _link_groups(t: Transmission) -> dict[str, str]:
    """Body (and ground) → a representative of the bodies links always join to it."""
    parent = {b: b for b in [*t.body_ids, GROUND]}

    def find(x: str) -> str:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for lk in t.links:
        ra, rb = find(lk.between[0]), find(lk.between[1])
        if ra == GROUND:
            ra, rb = rb, ra
        if ra != rb:
            parent[ra] = rb  # ground stays a root: its group is named GROUND
    return {b: find(b) for b in parent}


def _ground_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """The input or output held: by a link always (it never turns), by a brake when that
    brake is engaged (no gear has a ratio then). A shaft to ground is a spring, the way a
    fixed load or a test rig is modelled, and is not warned."""
    warnings: list[Issue] = []
    group = _link_groups(t)
    ends = (("input", t.input), ("output", t.output))
    for end, body in ends:
        if group[body] != group[GROUND]:
            continue
        i = next(k for k, lk in enumerate(t.links) if GROUND in lk.between)
        warnings.append(
            smap.issue(
                f"the {end} '{shorten(body)}' is linked to ground: it can never turn",
                ("links", i, "between"),
                "a link is always rigid, so no clutch state has a ratio; hold it by a brake "
                f"if it is held only sometimes, else check `{end}` and the links",
            )
        )
    for i, br in enumerate(t.brakes):
        for end, body in ends:
            if group[br.body] != group[body] or group[body] == group[GROUND]:
                continue
            via = "" if br.body == body else f" (through links to '{shorten(br.body)}')"
            if end == "output":
                hint = (
                    "engaged, it stops the output, so no gear with it engaged has a ratio; "
                    "as a parking lock that is plausible (leave it out of the gears you "
                    "analyse), otherwise check the body"
                )
            else:
                hint = (
                    "engaged, it stops the motor, so no gear with it engaged has a ratio; "
                    "check the body (a brake usually holds a ring, sun or carrier)"
                )
            warnings.append(
                smap.issue(
                    f"brake '{shorten(br.id)}' holds the {end} '{shorten(body)}'{via}",
                    ("brakes", i, "body"),
                    hint,
                )
            )
    return warnings


def _twin_element_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """Two shift elements on one pair of bodies act as one; an element across bodies that
    links already join never changes anything. One warning per pair of bodies."""
    warnings: list[Issue] = []
    group = _link_groups(t)
    items: list[tuple[str, str, str, str, Where]] = []
    for i, c in enumerate(t.clutches):
        items.append((c.id, "clutch", *c.between, ("clutches", i, "between")))
    for i, br in enumerate(t.brakes):
        items.append((br.id, "brake", br.body, GROUND, ("brakes", i, "body")))
    on_pair: dict[frozenset[str], list[tuple[str, str, str, str, Where]]] = {}
    for item in items:
        eid, kind, a, b, path = item
        if group[a] == group[b]:
            what = (
                f"holds '{shorten(a)}', which a link holds to ground"
                if b == GROUND
                else f"joins '{shorten(a)}' and '{shorten(b)}', which links already join"
            )
            warnings.append(
                smap.issue(
                    f"{kind} '{shorten(eid)}' {what}: it never changes anything",
                    path,
                    "remove the element or the link, or check its bodies",
                )
            )
        else:
            on_pair.setdefault(frozenset((group[a], group[b])), []).append(item)
    for twins in on_pair.values():
        if len(twins) < 2:
            continue
        (first, _, a0, b0, _), (eid, kind, a, b, path) = twins[0], twins[1]
        bodies = f"'{shorten(a)}'" if b == GROUND else f"'{shorten(a)}' and '{shorten(b)}'"
        more = [twin[0] for twin in twins[2:]]
        extra = ""
        if more:
            names = ", ".join(f"'{shorten(m)}'" for m in more[:3]) + (
                ", …" if len(more) > 3 else ""
            )
            extra = f"; so do {len(more)} more ({names})"
        warnings.append(
            smap.issue(
                f"{kind} '{shorten(eid)}' {'holds' if b == GROUND else 'joins'} {bodies} as "
                f"'{shorten(first)}' does"
                + ("" if {a, b} == {a0, b0} else " (through links)")
                + extra,
                path,
                "two elements on one pair of bodies act as one (a band and a one-way clutch "
                "on one drum are one element here): keep one, or check the bodies",
            )
        )
    return warnings


def _loose_body_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """A body nothing touches has a free rigid-body mode and takes part in no ratio."""
    touched: set[str] = set()
    for ps in t.planetary_sets:
        touched |= {ps.carrier, *ps.members.values()}
    for gp in t.gear_pairs:
        touched |= set(gp.gears)
    for item in (*t.shafts, *t.links, *t.clutches):
        touched |= set(item.between)
    touched |= {br.body for br in t.brakes}
    return [
        smap.issue(
            f"body '{shorten(b.id)}' is in no mesh, shaft, link or element: nothing connects it",
            ("bodies", i, "id"),
            "connect it (a set's members, a gear pair, a shaft or a link) or remove it; "
            "alone it adds a free rigid-body mode",
        )
        for i, b in enumerate(t.bodies)
        if b.id not in touched
    ]


def _kind_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """A body's kind that matches none of its roles in sets usually means a mixed-up id.
    A body may be the ring of one set and the sun of the next, so one matching role is
    enough; kinds shaft and other match any role."""
    roles: dict[str, list[tuple[str, Where]]] = {}
    for i, ps in enumerate(t.planetary_sets):
        roles.setdefault(ps.carrier, []).append(("carrier", ("planetary_sets", i, "carrier")))
        for role, body in ps.members.items():
            roles.setdefault(body, []).append((role, ("planetary_sets", i, "members", role)))
    warnings = []
    for b in t.bodies:
        if b.kind in ("shaft", "other") or b.id not in roles:
            continue
        kinds = {_role_kind(role) for role, _ in roles[b.id]}
        if b.kind in kinds:
            continue
        role, path = roles[b.id][0]
        warnings.append(
            smap.issue(
                f"'{shorten(b.id)}' is a {b.kind} but is used as {role}",
                path,
                f"its `kind` says {b.kind}; the model follows the role, so check the id here "
                "or the body's `kind`",
            )
        )
    return warnings


def _backlash_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """Backlash (the half dead band) of automotive gears is 10-100 µm, well under 1 % of
    the smaller base radius of its mesh (0.2 % in configs/paper_underdrive.yaml); above
    BACKLASH_WARN it is most likely a value written in mm or µm. One warning per written
    backlash (a `mesh_defaults` one serves many meshes), for its worst mesh."""
    worst: dict[Where, tuple[float, float, float, str, str]] = {}
    meshes: list[tuple[Mesh | None, Where, _Geared, str, str, str, str, str]] = []
    for i, ps in enumerate(t.planetary_sets):
        for name, (ra, rb, _) in ps.mesh_layout.items():
            where = ("planetary_sets", i, "meshes", name)
            gears = (ps.members[ra], ps.members[rb])
            meshes.append((ps.meshes.get(name), where, ps, ra, rb, *gears, f"{ps.id}.{name}"))
    for i, gp in enumerate(t.gear_pairs):
        a, b = gp.gears
        meshes.append((gp.mesh, ("gear_pairs", i, "mesh"), gp, a, b, a, b, gp.id))
    for given, own, part, ka, kb, ga, gb, mesh_id in meshes:
        props = given if given is not None else t.mesh_defaults
        if props is None or props.backlash <= 0:
            continue
        where = (*own, "backlash") if given is not None else ("mesh_defaults", "backlash")
        radii = [(r, g) for r, g in ((_base(part, ka), ga), (_base(part, kb), gb)) if r]
        if not radii:
            continue  # teeth without module: no radius to compare with
        r, gear = min(radii)
        ratio = props.backlash / r
        if ratio > BACKLASH_WARN and ratio > worst.get(where, (0.0,))[0]:
            worst[where] = (ratio, props.backlash, r, gear, mesh_id)
    return [
        smap.issue(
            f"backlash {b:g} m is {100 * ratio:.3g} % of the base radius {r:.4g} m of "
            f"'{shorten(gear)}' (mesh {shorten(mesh_id)})",
            where,
            "backlash is the half dead band in m along the line of action, typically "
            f"10-100 µm; above {100 * BACKLASH_WARN:g} % of the smaller base radius it is "
            "likely written in mm or µm",
        )
        for where, (ratio, b, r, gear, mesh_id) in worst.items()
    ]


def _module_warnings(t: Transmission, smap: SourceMap) -> list[Issue]:
    """Teeth without a module give ratios but no radii: modal, matrices and simulate
    cannot assemble the mesh stiffness."""
    parts = [("planetary_sets", i, p) for i, p in enumerate(t.planetary_sets)]
    parts += [("gear_pairs", i, p) for i, p in enumerate(t.gear_pairs)]
    return [
        smap.issue(
            f"tooth counts without `module` in '{shorten(p.id)}': modal and matrices need "
            "`module` to turn tooth counts into radii",
            (name, i, "teeth"),
            "add `module: <m>` (e.g. 0.002 for 2 mm); gear ratios need only the teeth",
        )
        for name, i, p in parts
        if p.teeth is not None and p.module is None
    ]


def _ring_fit(ps: PlanetarySet, where: Where, smap: SourceMap) -> list[Issue]:
    """Coaxiality of sun, planet and ring: r_ring ≈ r_sun + 2·r_planet."""
    if ps.type == "simple":
        sun, planet = "sun", "planet"
    elif ps.type == "ravigneaux":
        sun, planet = "sun_long", "planet_long"
    else:
        return []
    geo = _geo(ps)
    rs, rp, rr = geo[sun], geo[planet], geo["ring"]
    expected = rs + 2 * rp
    if math.isclose(rr, expected, rel_tol=0.02):
        return []
    unit = "teeth" if ps.teeth is not None else "m"
    return [
        smap.issue(
            f"ring {rr:g} {unit} differs from {sun} + 2·{planet} = {rs:g} + 2·{rp:g} = "
            f"{expected:g} {unit} by {100 * (rr - expected) / expected:+.1f} %",
            (*where, _geo_name(ps), "ring"),
            "planets of equal module fit only when the ring equals sun + 2·planet; "
            "check the values (profile shift or unequal modules can explain a small gap)",
        )
    ]


def user_error(t: Transmission, message: str, path: Where, hint: str | None = None) -> ConfigError:
    """A problem with what the user wrote that a later stage found: a ConfigError at the
    field's line when ``t`` was parsed from a file (its source map is kept), else without."""
    smap = t._smap if t._smap is not None else SourceMap(t.source)
    return ConfigError([_tidy(smap.issue(message, path, hint))])


def require_radii(t: Transmission) -> None:
    """Refuse, at its line, a set or pair with tooth counts but no module: the stiffness
    and damping matrices need radii (the kinematics do not)."""
    for group in ("planetary_sets", "gear_pairs"):
        for i, part in enumerate(getattr(t, group)):
            if part.teeth is not None and part.module is None:
                raise user_error(
                    t,
                    f"'{part.id}' gives tooth counts but no `module`, so its meshes have no "
                    "radii for the stiffness matrix",
                    (group, i, "teeth"),
                    "add `module:` [m] (e.g. 1.5e-3), or give `radii:` instead",
                )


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
        raise ConfigError([_tidy(e) for e in errors])
    t._source = smap.file
    t._warnings = [_tidy(w) for w in warnings]
    t._smap = smap
    return t

"""pydantic's validation errors as the user's Issues: at the line they wrote, in words of the
file format (no union branches, tags or pydantic wording), with a hint, and never echoing a
long value whole."""

from __future__ import annotations

import difflib
import re
from collections.abc import Sequence
from dataclasses import dataclass
from types import UnionType
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from ..errors import Issue, shorten
from .schema import Transmission


def close_matches(word: str, options: Sequence[str]) -> str | None:
    """Up to three ``options`` close to ``word``, quoted: "'ring1', 'ring2'"; None if none."""
    match = difflib.get_close_matches(str(word)[:100], list(options), n=3, cutoff=0.5)
    return ", ".join(f"'{m}'" for m in match) if match else None


def did_you_mean(
    word: str, options: Sequence[str], then: str | None = None, *, otherwise: str | None = None
) -> str | None:
    """The one hint for an unknown name (a field, id, preset, type or element):
    "did you mean 'x'?" with the closest ``options``, or ``otherwise`` when none is close,
    followed by ``then`` in either case."""
    close = close_matches(word, options)
    guess = f"did you mean {close}?" if close else otherwise
    return " ".join(part for part in (guess, then) if part) or None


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
        elif isinstance(node, (list, tuple)) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            return None
    return node


def _doc(root: Any) -> str:
    return "docs/yaml.md" if root is Transmission else "docs/simulation.md"


def _union_issue(step: _UnionStep, data: Any, root: type[BaseModel]) -> Issue:
    """One issue for a whole union: what may be written there."""
    value = _value_at(data, step.path)
    if step.discriminator is None:
        return Issue(
            f"write {_describe(Union[step.options])}",  # noqa: UP007 (a runtime union)
            step.path,
            hint=f"found {_what(value)}",
        )
    tags = [t for o in step.options for t in _tags(o, step.discriminator)]
    give = f"give `{step.discriminator}:` one of {', '.join(tags)}"
    if isinstance(value, dict) and step.discriminator in value:
        tag = value[step.discriminator]
        return Issue(
            f"unknown {step.discriminator} {shorten(repr(tag))}: {give}",
            (*step.path, step.discriminator),
            hint=did_you_mean(str(tag), tags, f"see {_doc(root)}"),
        )
    if isinstance(value, dict):
        return Issue(
            give, step.path, hint=f"each entry says what it is by its `type:`; see {_doc(root)}"
        )
    return Issue(
        f"write a mapping with `{step.discriminator}:` one of {', '.join(tags)}",
        step.path,
        hint=f"found {_what(value)}",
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


def _hint_for(err: ErrorDetails, walk: _Walk, root: type[BaseModel]) -> str | None:
    kind = err["type"]
    path = walk.path
    if not path:
        return None
    if kind == "extra_forbidden":
        if not _is_model(walk.parent):
            return None
        fields = list(walk.parent.model_fields)
        return did_you_mean(str(path[-1]), fields, f"allowed fields: {', '.join(fields)}")
    if kind == "missing":
        return f"add `{shorten(path[-1])}:` here (see {_doc(root)})"
    if kind in ("greater_than", "greater_than_equal"):
        return "inertias, radii, stiffnesses and counts must be positive; damping and backlash ≥ 0"
    if kind in _FLOAT_ERRORS:
        if isinstance(err.get("input"), bool):
            return f"`{str(err['input']).lower()}` is a yes/no value; write a number, e.g. 2.56e8"
        if isinstance(err.get("input"), str) and is_number(err["input"]):
            return "write the number without quotes: quoted, it is a text"
        return "write a plain number in SI units, e.g. 2.56e8"
    if kind == "finite_number":
        return "write a finite number in SI units: `.inf` and `.nan` are not values"
    if kind == "string_pattern_mismatch":
        return "ids start with a letter or _ and hold letters, digits, _ . -"
    if kind == "literal_error":
        options = re.findall(r"'([^']*)'", str(err.get("ctx", {}).get("expected", "")))
        return did_you_mean(str(err.get("input")), options)
    return None


def is_number(text: str) -> bool:
    """Whether a text reads as a number (a quoted value, a CSV cell or header)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def _message(err: ErrorDetails) -> str:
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


def pydantic_issues(
    exc: ValidationError, data: Any, root: type[BaseModel] | None = None
) -> list[Issue]:
    """pydantic's errors as Issues at the user's field paths (a source map places them);
    ``root`` is the model validated (a Transmission unless given), for the fields an
    unknown key could have meant.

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
                issues.append(_union_issue(step, data, root))
            break
        if skip:
            continue
        if (
            err["type"] == "missing"
            and path
            and any(o == path[:-1] and close_matches(str(path[-1]), [w]) for o, w in extra)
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
        issues.append(Issue(msg, path, hint=hint, at_key=at_key))
    return issues

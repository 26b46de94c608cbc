"""YAML reading that keeps the source position of every key and value.

Errors found later (by pydantic, or by the cross-reference checks) carry a field path
such as ``("bodies", 3, "inertia")``; :class:`SourceMap` turns that path back into the
line and column the user wrote, so every message can point at the file.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..errors import AT, ConfigError, FieldPath, Issue, field_text, shorten

Path_ = FieldPath

# A transmission or scenario is a few hundred values nested a few levels deep; these bounds
# are far beyond any real file and stop an alias bomb (anchors that refer to anchors that
# refer to anchors...) or a file of 100 000 `[` before they exhaust memory or the stack.
MAX_DEPTH = 64
MAX_VALUES = 100_000

_PLAIN_COLLECTION_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


@dataclass
class SourceMap:
    """Positions (1-based line, column) of the keys and values of one YAML document.

    An empty map (``SourceMap("<dict>")``) places issues of data built in code: the file
    is that name, there are no lines, and a hint's cited place is the field path."""

    file: str
    values: dict[Path_, tuple[int, int]] = field(default_factory=dict)
    keys: dict[Path_, tuple[int, int]] = field(default_factory=dict)

    def locate(self, path: Path_) -> tuple[int | None, int | None]:
        """Position of the value at ``path``, or of its nearest written ancestor."""
        path = tuple(path)
        while True:
            if path in self.values:
                return self.values[path]
            if path in self.keys:
                return self.keys[path]
            if not path:
                return (None, None)
            path = path[:-1]

    def where(self, path: Path_) -> str:
        """Where a field is written, for a message: 'line 12', or its field path."""
        line, _ = self.locate(path)
        return f"line {line}" if line is not None else field_text(tuple(path))

    def place(self, issue: Issue) -> Issue:
        """``issue`` at the line and column of its field (of the key itself with
        ``at_key``), with the place its hint cites, and path parts longer than 40
        characters shortened (no message repeats a long key whole). An issue already
        placed in a file (a torque table's row, the transmission a scenario names) keeps
        its place."""
        if issue.file is not None:
            return issue
        line, column = self.locate(issue.path)
        if issue.at_key and issue.path in self.keys:
            line, column = self.keys[issue.path]
        hint = issue.hint
        if issue.cite is not None and hint is not None:
            hint = hint.replace(AT, self.where(issue.cite))
        path = tuple(shorten(p) if isinstance(p, str) else p for p in issue.path)
        return dataclasses.replace(
            issue, path=path, file=self.file, line=line, column=column, hint=hint
        )

    def place_all(self, issues: list[Issue]) -> list[Issue]:
        return [self.place(i) for i in issues]

    def issue(
        self, message: str, path: Path_, hint: str | None = None, *, at_key: bool = False
    ) -> Issue:
        """An issue at ``path``, placed; ``at_key`` points at the key itself (a misspelt name)."""
        return self.place(Issue(message, tuple(path), hint=hint, at_key=at_key))


class _TooDeep(Exception):
    def __init__(self, mark: yaml.Mark):
        self.mark = mark


class _Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 floats (``1e8`` is a number), no yes/no booleans, and a
    bound on nesting depth (the composer recurses once per level)."""

    _depth = 0

    def compose_node(self, parent, index):  # type: ignore[override]
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _TooDeep(self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


# YAML 1.1 reads ``2.56e8`` as a string and ``on``/``no`` as booleans; engineers write
# the former and mean ids by the latter, so use the YAML 1.2 core schema's rules instead.
_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?$|^[-+]?\.(?:inf|Inf|INF)$"
    ),
    list("-+0123456789."),
)


def _tag_text(tag: str) -> str:
    """``tag:yaml.org,2002:omap`` as the user wrote it: ``!!omap``."""
    return shorten(tag.replace("tag:yaml.org,2002:", "!!"))


def _pos(mark: yaml.Mark) -> tuple[int, int]:
    return (mark.line + 1, mark.column + 1)


def _scalar(node: yaml.Node, path: Path_, smap: SourceMap, loader: _Loader) -> Any:
    """Construct a scalar (or key); an explicit tag it does not fit is a ConfigError."""
    try:
        return loader.construct_object(node, deep=True)
    except (ValueError, TypeError, KeyError, AttributeError):
        tag = node.tag.rsplit(":", 1)[-1]
        raise _located(
            f"cannot read {shorten(repr(node.value))} as {tag}",
            node,
            path,
            smap,
            "write a plain number of sensible length or a text, without `!!` tags",
        ) from None


def _located(
    message: str, at: yaml.Node | yaml.Mark, path: Path_, smap: SourceMap, hint: str
) -> ConfigError:
    """One issue placed at a node's start (or at a mark) of the file being read."""
    line, col = _pos(at.start_mark if isinstance(at, yaml.Node) else at)
    return ConfigError([Issue(message, path, smap.file, line, col, hint)])


def _first_too_large(root: yaml.Node) -> yaml.Node | None:
    """The first collection (in post-order: the innermost) that expands, through aliases,
    to more than MAX_VALUES values; shared nodes are counted once per use, as construction
    would, but measured once."""
    memo: dict[int, int] = {}
    found: list[yaml.Node] = []

    def size(node: yaml.Node, depth: int) -> int:
        if not isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
            return 1
        if id(node) in memo:
            return memo[id(node)]
        if depth > MAX_DEPTH:  # too deep (or an alias cycle): `_construct` says which
            return 1
        memo[id(node)] = 1  # a cycle counts once; `_construct` refuses it
        kids = node.value if isinstance(node, yaml.SequenceNode) else [v for _, v in node.value]
        total = 1 + sum(size(k, depth + 1) for k in kids)
        memo[id(node)] = total
        if total > MAX_VALUES and not found:
            found.append(node)
        return total

    size(root, 0)
    return found[0] if found else None


def _construct(
    node: yaml.Node,
    path: Path_,
    smap: SourceMap,
    loader: _Loader,
    active: frozenset = frozenset(),
) -> Any:
    if len(path) > MAX_DEPTH:
        raise _TooDeep(node.start_mark)
    smap.values[path] = _pos(node.start_mark)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        if node.tag not in _PLAIN_COLLECTION_TAGS:
            raise _located(
                f"the tag {_tag_text(node.tag)} is not allowed here",
                node,
                path,
                smap,
                "drop the `!!` or `!` tag: plain mappings and lists only",
            )
        if id(node) in active:
            raise _located(
                "an alias (`*name`) refers to the collection that contains it",
                node,
                path,
                smap,
                "an anchor cannot be used inside itself",
            )
        active = active | {id(node)}
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise _located(
                    "merge keys (`<<:`) are not supported",
                    key_node,
                    path,
                    smap,
                    "write the fields out; an anchor (`&name`) may still be reused whole "
                    "with `*name`",
                )
            key = _scalar(key_node, path, smap, loader)
            if not isinstance(key, (str, int)):
                raise ConfigError(
                    [
                        smap.issue(
                            f"a key must be a name, not {shorten(repr(key))}",
                            path,
                            "write `name: value`",
                        )
                    ]
                )
            key = str(key)
            sub = (*path, key)
            if key in out:
                raise _located(
                    f"key '{key}' is written twice",
                    key_node,
                    sub,
                    smap,
                    f"first written at line {smap.keys[sub][0]}; keep one of them",
                )
            smap.keys[sub] = _pos(key_node.start_mark)
            out[key] = _construct(value_node, sub, smap, loader, active)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_construct(v, (*path, i), smap, loader, active) for i, v in enumerate(node.value)]
    return _scalar(node, path, smap, loader)


def load_yaml(text: str, file: str = "<input>") -> tuple[Any, SourceMap]:
    """Parse one YAML document into plain Python data and its source map."""
    smap = SourceMap(file)
    loader = None
    try:
        loader = _Loader(text)
        node = loader.get_single_node()
        if node is None:
            raise ConfigError([Issue("the file is empty", (), file, 1, 1, "see docs/yaml.md")])
        big = _first_too_large(node)
        if big is not None:
            raise _located(
                f"this collection expands, through aliases, to more than {MAX_VALUES} values",
                big,
                (),
                smap,
                "aliases (`*name`) to anchors that hold further aliases multiply the "
                "data; write the values out or nest fewer aliases",
            )
        data = _construct(node, (), smap, loader)
    except _TooDeep as exc:
        raise _located(
            f"the data is nested more than {MAX_DEPTH} levels deep",
            exc.mark,
            (),
            smap,
            "a transmission or scenario needs a few levels; check for unclosed "
            "or repeated `[` and `{`, or aliases (`*name`) nested in aliases",
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        # "could not find expected ':'" is noticed on the line after the key that lacks it
        if exc.context == "while scanning a simple key" and exc.context_mark:
            mark = exc.context_mark
        where: tuple[int | None, int | None] = _pos(mark) if mark else (None, None)
        problem = shorten(exc.problem or str(exc), 200)
        if exc.context:
            context = exc.context
            if exc.context_mark and exc.context_mark is not mark:
                cl, cc = _pos(exc.context_mark)
                context += f" (started at line {cl}, column {cc})"
            problem = f"{context}, {problem}"
        if isinstance(exc, yaml.constructor.ConstructorError):
            message = f"YAML error: {problem}"
            hint = "write plain YAML: no `!!` tags and no `<<:` merge keys"
        else:
            message = f"YAML syntax error: {problem}"
            hint = "check the indentation and the `key: value` form on this line and the one above"
            if exc.context == "while scanning a simple key":
                hint = "write `key: value`, with a space after the colon"
        raise ConfigError([Issue(message, (), file, *where, hint)]) from None
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        line, col = before.count("\n") + 1, exc.position - (before.rfind("\n") + 1) + 1
        raise ConfigError(
            [
                Issue(
                    f"character {exc.character!r} is not allowed in YAML",
                    (),
                    file,
                    line,
                    col,
                    "is this a text file? remove control characters",
                )
            ]
        ) from None
    except yaml.YAMLError as exc:
        raise ConfigError([Issue(f"YAML error: {exc}", (), file)]) from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, smap


def read_text(path: str | Path, what: str = "file") -> str:
    """The UTF-8 text of a user's file; a missing, unreadable or non-UTF-8 file is a
    :class:`ConfigError` (the last at the line and column of the first bad byte)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except IsADirectoryError:
        raise ConfigError(
            [Issue(f"'{path}' is a folder, not a {what}", (), str(path), hint="give a file")]
        ) from None
    except OSError as exc:
        raise ConfigError(
            [Issue(f"cannot read the {what}: {exc.strerror}", (), str(path), hint="check the path")]
        ) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        col = len(before[before.rfind(b"\n") + 1 :].decode("utf-8", errors="replace")) + 1
        raise ConfigError(
            [
                Issue(
                    f"the {what} is not UTF-8 text (byte 0x{raw[exc.start]:02x})",
                    (),
                    str(path),
                    line,
                    col,
                    "save it as UTF-8 (an editor's 'save with encoding'; Latin-1 and "
                    "Windows-1252 files need converting)",
                )
            ]
        ) from None


def read_yaml(path: str | Path) -> tuple[Any, SourceMap]:
    """Read a YAML file; a missing or unreadable file is a :class:`ConfigError`."""
    return load_yaml(read_text(path), str(path))

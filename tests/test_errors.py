"""Every user mistake is a ConfigError that points at the line and says what to do.

Each file in ``tests/data/bad/`` holds one mistake, marked on its line by a ``# <- error``
comment; the expected line is found from that marker, never written here. ``# <- first``
marks the first of two clashing entries and ``# <- opened`` where an unclosed bracket was
opened: the message or hint must cite that line.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import plantrain as pt
from plantrain.config import presets

DATA = Path(__file__).parent / "data"
BAD = DATA / "bad"
GOOD = DATA / "good" / "minimal.yaml"

ERROR_MARK = "# <- error"


def marker_line(text: str, marker: str = ERROR_MARK) -> int:
    """1-based number of the only line carrying ``marker``."""
    lines = [n for n, line in enumerate(text.splitlines(), 1) if marker in line]
    assert len(lines) == 1, f"expected exactly one {marker!r} line, found {lines}"
    return lines[0]


def marker_column(text: str, token: str) -> int:
    """1-based column of the last ``token`` before the marker comment on the error line."""
    line = text.splitlines()[marker_line(text) - 1]
    code = line.split("#", 1)[0]
    assert token in code, f"{token!r} not on the marked line {line!r}"
    return code.rindex(token) + 1


# file -> what its first issue must say. `at`: the text the column points at (the
# last occurrence before the marker); `path`: the field path; `message` / `hint`:
# substrings; `cites`: markers whose line numbers the message or hint must name.
CASES: dict[str, dict] = {
    "unknown_id.yaml": {
        "path": ("planetary_sets", 0, "members", "ring"),
        "at": "rng1",
        "message": "unknown body 'rng1'",
        "hint": "did you mean 'ring1'",
    },
    "duplicate_id.yaml": {
        "path": ("bodies", 4, "id"),
        "at": "planet1",
        "message": "id 'planet1' is used twice",
        "hint": "first used at line",
        "cites": ["# <- first"],
    },
    "negative_inertia.yaml": {
        "path": ("bodies", 1, "inertia"),
        "at": "-2.0e-5",
        "message": "greater than 0",
        "hint": "positive",
    },
    "missing_field.yaml": {
        "path": ("bodies", 2, "inertia"),
        "at": "{",
        "message": "required",
        "hint": "add `inertia:`",
    },
    "wrong_type.yaml": {
        "path": ("planetary_sets", 0, "meshes", "ring_planet", "stiffness"),
        "at": "stiff",
        "message": "valid number",
        "hint": "plain number",
    },
    "yaml_syntax.yaml": {"message": "YAML syntax error", "hint": "indentation"},
    "yaml_unclosed.yaml": {
        "message": "flow mapping",
        "hint": "key: value",
        "cites": ["# <- opened"],
    },
    "yaml_no_space.yaml": {
        "at": "output",
        "message": "YAML syntax error",
        "hint": "space after the colon",
    },
    "self_clutch.yaml": {
        "path": ("clutches", 0, "between"),
        "at": "[",
        "message": "'C_lock' joins 'carrier1' to itself",
        "hint": "brake",
    },
    "unknown_field.yaml": {
        "path": ("bodies", 3, "inerta"),
        "at": "inerta",
        "message": "unknown field 'inerta'",
        "hint": "did you mean 'inertia'",
        "only": True,  # not also a "Field required" for `inertia`
    },
    "duplicate_key.yaml": {
        "path": ("planetary_sets", 0, "planets"),
        "at": "planets",
        "message": "key 'planets' is written twice",
        "hint": "first written at line",
        "cites": ["# <- first"],
    },
    "bad_mesh_name.yaml": {
        "path": ("planetary_sets", 0, "meshes", "planet_planet"),
        "at": "planet_planet",
        "message": "not a mesh of a simple set",
        "hint": "sun_planet, ring_planet",
    },
    "unknown_kind.yaml": {
        "path": ("bodies", 2, "kind"),
        "at": "carier",
        "message": "'carrier'",
        "hint": "did you mean 'carrier'",
    },
}


def test_every_bad_file_has_a_case():
    files = [p.name for p in BAD.glob("*.yaml") if p.name != "cli_arguments.yaml"]
    assert sorted(files) == sorted(CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_raises_config_error_at_the_marked_line(name):
    case = CASES[name]
    path = BAD / name
    text = path.read_text(encoding="utf-8")
    with pytest.raises(pt.ConfigError) as info:
        pt.load(path)
    issues = info.value.issues
    assert issues, "a ConfigError must carry at least one issue"
    first = issues[0]
    assert isinstance(first, pt.errors.Issue)
    assert first.file == str(path)
    assert first.line == marker_line(text), first.format()
    if "at" in case:
        assert first.column == marker_column(text, case["at"]), first.format()
    if "path" in case:
        assert first.path == case["path"], first.format()
    assert case["message"] in first.message, first.format()
    assert first.hint, f"{name}: no hint in {first.format()}"
    assert case["hint"] in first.hint, first.format()
    for marker in case.get("cites", []):
        assert f"line {marker_line(text, marker)}" in f"{first.message} {first.hint}"
    if case.get("only"):
        assert len(issues) == 1, str(info.value)
    # the exception text is what a library user sees: every issue, file:line first
    assert str(info.value).startswith(f"{path}:{first.line}:")


def assert_clean_failure(result) -> None:
    """A refusal: exit 2 and an ``error:`` message, no traceback."""
    assert result.code == 2, result.err
    assert "Traceback" not in result.err
    assert "internal error" not in result.err
    assert result.err.startswith("error: "), result.err


@pytest.mark.parametrize("name", sorted(CASES))
def test_cli_validate_bad_file(cli, name):
    path = BAD / name
    line = marker_line(path.read_text(encoding="utf-8"))
    result = cli("validate", str(path))
    assert_clean_failure(result)
    first = result.err.splitlines()[0]
    # error: FILE:LINE:COL: field.path: message
    field = r"(?:\(top level\)|[\w.\[\]-]+)"
    assert re.match(rf"error: {re.escape(str(path))}:{line}:\d+: {field}: \S", first), first
    assert "\n    hint: " in result.err


def test_cli_validate_good_file(cli):
    result = cli("validate", str(GOOD))
    assert result.code == 0, result.err
    assert result.out.startswith("ok: ")
    assert result.err == ""


def test_good_file_loads_without_warnings():
    t = pt.load(GOOD).transmission
    assert t.warnings == []
    assert (t.input, t.output) == ("sun1", "carrier1")
    assert t.element_ids == ["B_ring"]


def test_cli_unknown_engage(cli):
    result = cli("matrices", str(GOOD), "--engage", "NOPE")
    assert_clean_failure(result)
    assert "NOPE" in result.err
    assert "B_ring" in result.err  # says what can be engaged
    assert result.out == ""


def test_cli_known_engage(cli):
    result = cli("matrices", str(GOOD), "--engage", "B_ring")
    assert result.code == 0, result.err


def test_cli_nonexistent_file(cli, tmp_path):
    result = cli("validate", "nonexistent.yaml", cwd=tmp_path)
    assert_clean_failure(result)
    assert "nonexistent.yaml" in result.err
    assert "cannot read" in result.err


def test_cli_unknown_preset(cli, tmp_path):
    result = cli("validate", "not-a-preset", cwd=tmp_path)
    assert_clean_failure(result)
    assert "not-a-preset" in result.err
    for name in presets.available():
        assert name in result.err


# ----------------------------------------------------- YAML oddities, from text


MINIMAL = GOOD.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("title: minimal", "title: !!int minimal", "cannot read 'minimal simple"),
        ("title: minimal simple planetary set", "title: &t [*t]", "alias"),
        ("title: minimal", "title: mini\x00mal", "not allowed"),
        (
            "  - {id: sun1, kind: sun, inertia: 1.0e-4}",
            "  - {<<: {kind: sun}, id: sun1, inertia: 1.0e-4}",
            "merge keys",
        ),
    ],
    ids=["bad-tag", "recursive-alias", "control-char", "merge-key"],
)
def test_yaml_oddities_are_config_errors(old, new, message):
    assert MINIMAL.count(old) == 1
    text = MINIMAL.replace(old, new)
    line = next(n for n, s in enumerate(text.splitlines(), 1) if new.split("\n")[0] in s)
    with pytest.raises(pt.ConfigError) as info:
        pt.loads(text, "odd.yaml")
    first = info.value.issues[0]
    assert first.file == "odd.yaml"
    assert first.line == line, first.format()
    assert message in first.message, first.format()
    assert first.hint


# ------------------------------------------------------------------ ring-fit warning


RADII = "radii: {sun: 0.02, planet: 0.015, ring: 0.05}"


def test_ring_fit_warning(cli, tmp_path):
    # sun + 2·planet = 0.05 m; a 0.053 m ring is 6 % off
    assert MINIMAL.count(RADII) == 1
    text = MINIMAL.replace(RADII, RADII.replace("ring: 0.05", "ring: 0.053"))
    path = tmp_path / "misfit.yaml"
    path.write_text(text, encoding="utf-8")
    t = pt.load(path).transmission  # loads: a warning, not an error
    assert len(t.warnings) == 1
    w = t.warnings[0]
    for number in ("0.053", "0.02", "0.015", "0.05", "+6.0 %"):
        assert number in w.message, w.message
    assert w.file == str(path)
    assert w.line == next(n for n, s in enumerate(text.splitlines(), 1) if "radii:" in s)
    assert w.path == ("planetary_sets", 0, "radii", "ring")
    assert w.hint

    result = cli("validate", str(path))
    assert result.code == 0, result.err
    assert result.err.startswith(f"warning: {path}:{w.line}:")
    assert "Traceback" not in result.err


def test_ring_within_tolerance_has_no_warning():
    text = MINIMAL.replace(RADII, RADII.replace("ring: 0.05", "ring: 0.0505"))  # +1 %
    assert pt.loads(text).transmission.warnings == []

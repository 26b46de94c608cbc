"""The bad-input corpus: every file under ``tests/data/bad/<kind>/`` and every case of
``tests/data/bad/cli_arguments.yaml`` is refused with exit 2, at the marked line, with a
hint, never a traceback; every file under ``tests/data/warn/`` passes with the warning.

A corpus file starts with header comments::

    # rule: 2                          (the rule of docs/yaml.md#refused-and-warned it exercises)
    # expect: is not finite            (a substring of the error's message)
    # hint: finite number              (optional: a substring of its hint)
    # at: .nan                         (optional: the token the column points at)
    # command: modes                   (optional: the command to run, default validate)
    # error-in: name.csv               (optional: the file, next to it, holding the marker)

and one line carrying ``# <- error`` (``# <- warning`` for warnings): the line the message
must name. The expected line is read from the marker, never written in a test.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from plantrain.output.cli import main

DATA = Path(__file__).parent / "data"
BAD = DATA / "bad"
WARN = DATA / "warn"
KINDS = ("transmission", "scenario", "table")
RULES = {"1", "2", "3", "4", "5", "6", "7"}

BAD_FILES = sorted(p for kind in KINDS for p in (BAD / kind).glob("*.yaml"))
WARN_FILES = sorted(WARN.glob("*.yaml"))
CLI_CASES = yaml.safe_load((BAD / "cli_arguments.yaml").read_text(encoding="utf-8"))

BLOCK = re.compile(
    r"^(?P<kind>error|warning): (?P<file>[^\n]*?):(?P<line>\d+)(?::(?P<col>\d+))?: "
    r"(?P<message>[^\n]*)(?:\n    hint: (?P<hint>[^\n]*))?",
    re.M,
)


def header(path: Path) -> dict[str, str]:
    out = {}
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        m = re.match(r"# (rule|expect|hint|at|command|error-in|warn): (.*)$", line)
        if not m:
            break
        out[m.group(1)] = m.group(2).strip()
    return out


def marker(path: Path, mark: str) -> tuple[int, str]:
    """1-based line carrying ``mark``, and that line's code before the marker."""
    lines = path.read_bytes().decode("latin-1").splitlines()
    found = [(n, s) for n, s in enumerate(lines, 1) if mark in s]
    assert len(found) == 1, f"{path}: expected one {mark!r} line, found {len(found)}"
    n, text = found[0]
    return n, text[: text.index(mark)]


def run(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def assert_clean(err: str) -> None:
    assert "Traceback" not in err and "internal error" not in err, err
    assert "RuntimeWarning" not in err, err


def test_corpus_size_and_rules():
    """At least 60 kinds, each naming a rule; every rule 1-5 and 7 has cases."""
    kinds = len(BAD_FILES) + len(CLI_CASES) + len(WARN_FILES)
    assert kinds >= 60, kinds
    rules = [header(p).get("rule") for p in BAD_FILES + WARN_FILES]
    rules += [str(c["rule"]) for c in CLI_CASES]
    assert set(rules) <= RULES and None not in rules
    assert {"1", "2", "3", "4", "5", "7"} <= set(rules)


@pytest.mark.parametrize("path", BAD_FILES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_bad_file_is_refused_at_its_line(path: Path, capsys):
    head = header(path)
    assert "expect" in head and "rule" in head, f"{path}: header lacks rule or expect"
    target = path.parent / head["error-in"] if "error-in" in head else path
    line, code = marker(target, "# <- error")
    command = head.get("command", "validate").split()
    status, _, err = run([command[0], str(path), *command[1:]], capsys)
    assert_clean(err)
    assert status == 2, err
    blocks = [m for m in BLOCK.finditer(err) if m["kind"] == "error" and m["file"] == str(target)]
    assert blocks, f"no error located in {target}:\n{err}"
    first = blocks[0]
    assert int(first["line"]) == line, err
    assert head["expect"] in first["message"], err
    if "hint" in head:
        assert first["hint"] and head["hint"] in first["hint"], err
    if "at" in head:
        assert head["at"] in code, f"{head['at']!r} is not on the marked line"
        assert int(first["col"]) == code.rindex(head["at"]) + 1, err
    assert len(first["message"]) < 300, "a message must not echo a long value"


@pytest.mark.parametrize("path", WARN_FILES, ids=lambda p: p.stem)
def test_suspicious_file_is_warned_at_its_line(path: Path, capsys):
    head = header(path)
    line, _ = marker(path, "# <- warning")
    status, out, err = run(["validate", str(path)], capsys)
    assert_clean(err)
    assert status == 0, err
    assert out.startswith("ok: ")
    blocks = [m for m in BLOCK.finditer(err) if m["kind"] == "warning" and head["warn"] in m[0]]
    assert blocks, err
    assert int(blocks[0]["line"]) == line, err


# --------------------------------------------------------------- command-line arguments


def _many_elements(n: int) -> str:
    """The minimal transmission with ``n`` extra clutches between sun and ring."""
    text = (DATA / "good" / "minimal.yaml").read_text(encoding="utf-8")
    clutches = "\nclutches:\n" + "".join(
        f"  - {{id: C{k}, between: [sun1, ring1]}}\n" for k in range(n)
    )
    return text + clutches


def _many_planets(n: int) -> str:
    text = (DATA / "good" / "minimal.yaml").read_text(encoding="utf-8")
    assert text.count("planets: 3") == 1
    return text.replace("planets: 3", f"planets: {n}")


@pytest.fixture
def workdir(tmp_path: Path) -> dict[str, str]:
    """Copies of a transmission, a scenario naming it and a torque table, in a temp folder:
    a case that wrongly succeeds harms only the copies."""
    for name in ("minimal.yaml", "scenario.yaml", "torque.csv"):
        shutil.copy(DATA / "good" / name, tmp_path / name)
    (tmp_path / "many_elements.yaml").write_text(_many_elements(20), encoding="utf-8")
    (tmp_path / "many_planets.yaml").write_text(_many_planets(1_000_000), encoding="utf-8")
    (tmp_path / "sub").mkdir()
    files = {"base": "minimal.yaml", "scenario": "scenario.yaml", "torque": "torque.csv"}
    files |= {"many_elements": "many_elements.yaml", "many_planets": "many_planets.yaml"}
    out = {key: str(tmp_path / name) for key, name in files.items()}
    out["tmp"] = str(tmp_path)
    return out


@pytest.mark.parametrize("case", CLI_CASES, ids=[c["id"] for c in CLI_CASES])
def test_bad_arguments_are_refused(case: dict, workdir: dict[str, str], capsys):
    before = {p: Path(p).read_bytes() for k, p in workdir.items() if k != "tmp"}
    argv = [str(a).format(**workdir) for a in case["args"]]
    try:
        status, _, err = run(argv, capsys)
    except SystemExit as exc:  # argparse's own refusals
        status, err = exc.code, capsys.readouterr().err
    assert_clean(err)
    assert status == 2, err
    assert case["expect"] in err, err
    if "hint" in case:
        assert case["hint"] in err, err
    for p, content in before.items():
        assert Path(p).read_bytes() == content, f"{p} was changed"
    assert len(err) < 2000

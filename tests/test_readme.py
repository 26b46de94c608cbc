"""The README does what it says: its opening commands are what CI runs, every command it lists
is one the CLI accepts, and its Python blocks run.

A ```python block runs as written, whatever it says, statement by statement, from a folder
holding a copy of configs/ (so relative paths resolve and written files land there). A
statement whose line ends in ``# -> VALUE`` must give VALUE: its value's repr or str, or
something equal to VALUE evaluated in the block's names (for an assignment, the value
assigned). A block written as a doctest (``>>>`` prompts) runs as a doctest instead.
"""

from __future__ import annotations

import ast
import doctest
import re
import shlex
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from plantrain.output.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
FENCE = re.compile(r"^```(?P<lang>[\w+-]*)[ \t]*\n(?P<body>.*?)^```[ \t]*$", re.M | re.S)
EXPECT = re.compile(r"#\s*->\s*(?P<value>.+?)\s*$")


def blocks(path: Path, lang: str) -> list[tuple[int, str]]:
    """(first line number, text) of each fenced block of ``lang`` in ``path``."""
    text = path.read_text(encoding="utf-8")
    return [
        (text.count("\n", 0, m.start("body")) + 1, m.group("body"))
        for m in FENCE.finditer(text)
        if m.group("lang") == lang
    ]


def test_ci_runs_the_readme_commands():
    readme = (ROOT / "README.md").read_text().split("```")[1].strip().splitlines()
    ci = [
        line
        for line in (ROOT / ".ci" / "run").read_text().splitlines()
        if line and not line.startswith(("#", "set ", "cd "))
    ]
    assert len(readme) == 2, "the README opens with two commands: set up, then test"
    assert ci[:2] == readme  # verbatim, first; the gates follow
    assert "pytest" in readme[1]
    assert ci[2:] == [
        "ruff check .",
        "ruff format --check $(git ls-files '*.py')",
        "mypy plantrain",
    ]


def _commands() -> list[list[str]]:
    """Every ``plantrain ...`` line of the README's plain blocks, split as a shell would."""
    out = []
    for _, body in blocks(README, ""):
        for line in body.splitlines():
            words = shlex.split(line, comments=True)
            out += [words[1:]] if words[:1] == ["plantrain"] else []
            for k, word in enumerate(words[:-1]):  # `... && plantrain modes ev-mst`
                if word == "&&" and words[k + 1] == "plantrain":
                    out.append(words[k + 2 :])
    return out


def test_the_readme_lists_commands():
    assert len(_commands()) >= 10


@pytest.mark.parametrize("args", _commands(), ids=" ".join)
def test_every_readme_command_is_one_the_cli_accepts(args, capsys):
    """The command and its options parse (nothing runs), and the shipped files it names exist."""
    try:
        build_parser().parse_args(args)
    except SystemExit:
        pytest.fail(f"plantrain {' '.join(args)}: {capsys.readouterr().err}")
    for word in args:
        if word.startswith("configs/"):
            assert (ROOT / word).is_file(), word


# --------------------------------------------------------------------------- Python blocks


def _matches(value: Any, expected: str, names: dict[str, Any]) -> bool:
    if expected in (repr(value), str(value)):
        return True
    try:
        wanted = eval(expected, names)  # noqa: S307 - the README's own text
    except Exception:
        return False
    try:
        return bool(wanted == value)
    except ValueError:  # arrays: equal element by element
        return bool(np.array_equal(np.asarray(wanted), np.asarray(value)))


def _value(statement: ast.stmt, names: dict[str, Any], source: str) -> Any:
    """The value a ``# ->`` comment speaks of: the expression's, or the one assigned."""
    if isinstance(statement, ast.Expr):
        return eval(compile(ast.Expression(statement.value), source, "eval"), names)  # noqa: S307
    if isinstance(statement, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
        target = statement.targets[-1] if isinstance(statement, ast.Assign) else statement.target
        return eval(ast.unparse(target), names)  # noqa: S307
    raise AssertionError(f"{source}: a '# ->' comment on a statement without a value")


def run_block(text: str, first_line: int, source: str) -> int:
    """Run one block (see the module's docstring); the number of checks it made."""
    names: dict[str, Any] = {"__name__": "__readme__"}
    if any(line.lstrip().startswith(">>> ") for line in text.splitlines()):
        test = doctest.DocTestParser().get_doctest(text, names, source, source, first_line - 1)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
        report: list[str] = []
        runner.run(test, out=report.append)
        if runner.failures:
            raise AssertionError("".join(report))
        return runner.tries
    lines = text.splitlines()
    tree = ast.parse(text, source)
    assert tree.body, f"{source}: an empty block"
    checks = 0
    for statement in tree.body:
        own = lines[statement.lineno - 1 : statement.end_lineno]
        where, code = f"{source}:{first_line + statement.lineno - 1}", "\n".join(own)
        module = ast.Module(body=[statement], type_ignores=[])
        ast.increment_lineno(module, first_line - 1)  # tracebacks name the README's lines
        try:
            exec(compile(module, source, "exec"), names)  # noqa: S102 - the README's own text
        except Exception as exc:
            raise AssertionError(f"{where}: {code}\n  raised {type(exc).__name__}: {exc}") from exc
        found = [m for line in own if (m := EXPECT.search(line))]
        if found:
            value = _value(statement, names, source)
            if not _matches(value, found[-1]["value"], names):
                raise AssertionError(f"{where}: {code}\n  gave {value!r}")
            checks += 1
    return checks


PYTHON_BLOCKS = blocks(README, "python")


def test_the_readme_has_a_python_block():
    assert PYTHON_BLOCKS


@pytest.mark.kernel  # the README simulates
@pytest.mark.parametrize(
    ("first_line", "text"), PYTHON_BLOCKS, ids=[f"line{n}" for n, _ in PYTHON_BLOCKS]
)
@pytest.mark.kernel
def test_readme_python_block_runs(first_line, text, tmp_path, monkeypatch):
    shutil.copytree(ROOT / "configs", tmp_path / "configs")
    monkeypatch.chdir(tmp_path)
    run_block(text, first_line, "README.md")


# ------------------------------------------------------------------ the runner itself


def test_the_block_runner_checks_values_and_names_the_line():
    text = "x = 2 + 2  # -> 4\nname = \"ev\"\nname.upper()  # -> 'EV'\n[x, x]  # -> [2 * 2, 4]\n"
    assert run_block(text, 10, "R.md") == 3
    with pytest.raises(AssertionError, match=r"R\.md:11: y = 1 \+ 1  # -> 3\n  gave 2"):
        run_block("x = 1\ny = 1 + 1  # -> 3\n", 10, "R.md")
    with pytest.raises(AssertionError, match=r"R\.md:12: 1 / 0\n  raised ZeroDivisionError"):
        run_block("a = 1\nb = 2\n1 / 0\n", 10, "R.md")


def test_the_block_runner_runs_doctests():
    assert run_block(">>> 1 + 1\n2\n>>> 'a' * 3\n'aaa'\n", 1, "R.md") == 2
    with pytest.raises(AssertionError, match=r"Expected:\s+3\s+Got:\s+2"):
        run_block(">>> 1 + 1\n3\n", 1, "R.md")

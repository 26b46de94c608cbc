"""The ``>>>`` examples in plantrain's docstrings run, and give what they show.

Every module of the package whose source holds an example is one test (run from the
repository's root, so relative paths such as ``configs/...`` resolve); an example that should
not run (a long simulation) says ``# doctest: +SKIP``.
"""

from __future__ import annotations

import doctest
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "plantrain"

pytestmark = pytest.mark.kernel  # an example may simulate: after the kernel's warm-up


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules_with_examples() -> list[str]:
    """Modules whose source shows a ``>>>`` prompt; found without importing anything."""
    return sorted(
        _module_name(path)
        for path in PACKAGE.rglob("*.py")
        if path.name != "__main__.py" and ">>> " in path.read_text(encoding="utf-8")
    )


def test_the_api_modules_carry_examples():
    assert {"plantrain", "plantrain.drivetrain", "plantrain.examples"} <= set(
        modules_with_examples()
    )


@pytest.mark.parametrize("name", modules_with_examples())
def test_module_examples(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    module = importlib.import_module(name)
    found = doctest.DocTestFinder(exclude_empty=True).find(module, name)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    for test in sorted(found, key=lambda t: t.name):
        runner.run(test, out=report.append)
    assert runner.tries > 0, f"{name}: its '>>>' lines are not in a docstring doctest finds"
    if runner.failures:
        raise AssertionError("".join(report))

"""The layout holds: each layer imports only the layers before it, modules and functions stay
short, and the rigid view runs without the compiled dynamics."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "plantrain"

# a layer may import (at module level) the layers listed; anything else only inside a function
ALLOWED = {
    "errors": set(),
    "config": {"errors"},
    "structure": {"errors", "config"},
    "analysis": {"errors", "config", "structure"},
    "dynamics": {"errors", "config", "structure", "analysis"},
    "state": {"errors", "config"},
    "drivetrain": {"errors", "config", "state"},
    "scenario": {"errors", "config", "drivetrain", "state"},
    "examples": {"errors", "config", "drivetrain"},
    "output": {
        "errors",
        "config",
        "structure",
        "analysis",
        "dynamics",
        "drivetrain",
        "state",
        "scenario",
    },
}
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80
LONG_BY_DESIGN = {("plantrain.dynamics.kernel", "run")}  # the compiled main loop


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "plantrain"


def _module_level_imports(module: str, path: Path) -> set[str]:
    """plantrain modules imported by top-level statements, TYPE_CHECKING blocks excluded."""
    here = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    found = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            continue
        for sub in ast.walk(node):
            if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef)):
                break
            if isinstance(sub, ast.ImportFrom):
                base = here[: len(here) - sub.level + 1] if sub.level else []
                target = ".".join(base + ([sub.module] if sub.module else []))
                if target.startswith("plantrain"):
                    found.add(target)
                    found.update(f"{target}.{a.name}" for a in sub.names)
            elif isinstance(sub, ast.Import):
                found.update(a.name for a in sub.names if a.name.startswith("plantrain"))
    return found


MODULES = _modules()


@pytest.mark.parametrize("module", [m for m in MODULES if _layer(m) in ALLOWED])
def test_a_layer_imports_only_the_layers_before_it(module):
    layer = _layer(module)
    wrong = {
        target
        for target in _module_level_imports(module, MODULES[module])
        if target in MODULES and _layer(target) not in ALLOWED[layer] | {layer}
    }
    assert not wrong, f"{module} ({layer}) imports {sorted(wrong)} at module level"


def test_modules_and_functions_are_short():
    long_modules = {
        name: n
        for name, path in MODULES.items()
        if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES
    }
    long_functions = {}
    for name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES and (name, node.name) not in LONG_BY_DESIGN:
                    long_functions[f"{name}.{node.name}"] = n
    assert not long_modules, f"modules over {MAX_MODULE_LINES} lines: {long_modules}"
    assert not long_functions, f"functions over {MAX_FUNCTION_LINES} lines: {long_functions}"


def test_the_api_and_the_rigid_view_import_neither_numba_nor_matplotlib():
    code = (
        "import sys, plantrain as pt\n"
        "dt = pt.load('ev-mst')\n"
        "st = dt.gear(1); st.ratio; st.M; st.modes(); dt.gears(); dt.campbell()\n"
        "print(sorted(m for m in ('numba', 'matplotlib') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"

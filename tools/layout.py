"""Print plantrain's layout: lines per module, the longest functions, and which package imports
which. Run from the repository root: ``python3 tools/layout.py`` (``--functions N`` lists
functions longer than N lines, default 80)."""

from __future__ import annotations

import argparse
import ast
from collections import defaultdict
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "plantrain"


def modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports(name: str, path: Path, module_level: bool = False) -> set[str]:
    """The plantrain modules this module imports: anywhere in the file, or with
    ``module_level`` only by top-level statements (``if TYPE_CHECKING:`` blocks and function
    bodies left out)."""
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]
    tree = ast.parse(path.read_text())
    found = set()
    for node in _statements(tree, module_level):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("plantrain"):
                found.add(target)
                found.update(f"{target}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("plantrain"))
    return found


def _statements(tree: ast.Module, module_level: bool) -> list[ast.AST]:
    if not module_level:
        return list(ast.walk(tree))
    out: list[ast.AST] = []
    todo: list[ast.AST] = list(tree.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            todo.extend(node.orelse)
            continue
        out.append(node)
        todo.extend(ast.iter_child_nodes(node))
    return out


def long_functions(path: Path, limit: int) -> list[tuple[str, int]]:
    """(name, lines) of every function in ``path`` longer than ``limit`` lines."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            length = node.end_lineno - node.lineno + 1
            if length > limit:
                out.append((node.name, length))
    return out


def layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "plantrain"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--functions", type=int, default=80)
    args = ap.parse_args()
    mods = modules()
    print("lines  module")
    for name, path in mods.items():
        print(f"{len(path.read_text().splitlines()):5d}  {name}")
    print(f"\nfunctions over {args.functions} lines")
    for name, path in mods.items():
        for fn, n in long_functions(path, args.functions):
            print(f"{n:5d}  {name}.{fn}")
    edges: dict[str, set[str]] = defaultdict(set)
    for name, path in mods.items():
        for target in imports(name, path):
            if target in mods and layer(target) != layer(name):
                edges[layer(name)].add(layer(target))
    print("\npackage imports (module-level and deferred)")
    for src in sorted(edges):
        print(f"  {src:10s} -> {', '.join(sorted(edges[src]))}")


if __name__ == "__main__":
    main()

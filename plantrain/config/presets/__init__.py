"""Shipped transmissions, loadable by name.

Each preset is a YAML file in this folder. Other packages can add presets through the
``plantrain.presets`` entry-point group: each entry point names a YAML file path (or a
callable returning one).
"""

from __future__ import annotations

from importlib import metadata, resources
from pathlib import Path


def _entry_point_presets() -> dict[str, Path]:
    found: dict[str, Path] = {}
    for ep in metadata.entry_points(group="plantrain.presets"):
        target = ep.load()
        found[ep.name] = Path(target() if callable(target) else target)
    return found


def available() -> dict[str, Path]:
    """Preset name → YAML file, shipped ones first."""
    shipped = {
        p.name[: -len(".yaml")]: Path(str(p))
        for p in resources.files(__name__).iterdir()
        if p.name.endswith(".yaml")
    }
    return {**dict(sorted(shipped.items())), **_entry_point_presets()}


def path(name: str) -> Path | None:
    """The file of preset ``name``, or None."""
    return available().get(name)

"""Loading a transmission from a file or a preset name."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import ConfigError, Issue
from . import presets
from .io import SourceMap, load_yaml, read_yaml
from .messages import did_you_mean
from .schema import Transmission, parse_transmission


def resolve(source: str | Path) -> Path:
    """A YAML path, or the file of a preset name; unknown names list the valid ones."""
    p = Path(source)
    if p.suffix.lower() in (".yaml", ".yml") or p.exists():
        return p
    found = presets.path(str(source))
    if found is not None:
        return found
    names = list(presets.available())
    hint = did_you_mean(str(source), names, f"presets: {', '.join(names)}")
    raise ConfigError(
        [Issue(f"'{source}' is neither a YAML file nor a preset", (), str(source), hint=hint)]
    )


def is_scenario(data: Any) -> bool:
    """Whether parsed YAML is a scenario (it names a transmission) rather than a transmission."""
    return isinstance(data, dict) and "transmission" in data and "bodies" not in data


def _transmission(data: Any, smap: SourceMap) -> Transmission:
    if is_scenario(data):
        raise ConfigError(
            [
                smap.issue(
                    "this is a scenario, not a transmission",
                    ("transmission",),
                    f"run it with `plantrain simulate {smap.file}`; the transmission it "
                    "names is the one to give here",
                    at_key=True,
                )
            ]
        )
    return parse_transmission(data, smap)


def load(source: str | Path) -> Transmission:
    """Read and validate a transmission from a YAML path or a preset name."""
    data, smap = read_yaml(resolve(source))
    return _transmission(data, smap)


def loads(text: str, name: str = "<string>") -> Transmission:
    """Validate a transmission from YAML text."""
    data, smap = load_yaml(text, name)
    return _transmission(data, smap)

"""Shipped examples load cleanly, and the editable copy of the preset matches the preset."""

from pathlib import Path

import pytest

import plantrain as pt
from plantrain.config import presets as shipped
from plantrain.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = sorted((ROOT / "configs").glob("*.yaml"))


def is_scenario(path: Path) -> bool:
    return "\ntransmission:" in path.read_text(encoding="utf-8")


def test_the_shipped_examples_are_there():
    """The README's list: four transmissions and the two simulation scenarios (and the
    transmission one of them names)."""
    names = {p.name for p in CONFIGS}
    assert {"ev_mst.yaml", "zf_8hp70.yaml", "zf_6hp26.yaml", "paper_section3d.yaml"} <= names
    assert {p.name for p in CONFIGS if is_scenario(p)} == {
        "paper_section4.yaml",
        "ev_mst_upshifts.yaml",
    }


@pytest.mark.parametrize("path", [p for p in CONFIGS if not is_scenario(p)], ids=lambda p: p.name)
def test_transmission_loads_without_warnings(path):
    dt = pt.load(path)
    assert dt.transmission.citation, "every shipped example names its source"
    assert list(dt.warnings) == []


@pytest.mark.parametrize("path", [p for p in CONFIGS if is_scenario(p)], ids=lambda p: p.name)
def test_scenario_loads_without_warnings(path):
    sc, t = load_scenario(path)
    assert sc.notes, "every shipped scenario states the values it chose"
    assert sc.warnings == [] and t.warnings == []


def test_every_preset_loads_without_warnings(presets):
    assert sorted(presets) == sorted(shipped.available()) and "ev-mst" in presets
    for name, dt in presets.items():
        assert dt.transmission.citation, name
        assert list(dt.warnings) == [], name


def test_config_copy_of_the_preset_is_the_preset():
    assert (ROOT / "configs" / "ev_mst.yaml").read_text() == shipped.path("ev-mst").read_text()

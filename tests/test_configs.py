"""Shipped examples load cleanly, and the editable copy of the preset matches the preset."""

from pathlib import Path

import pytest

import plantrain as pt
from plantrain.config import presets
from plantrain.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("path", sorted((ROOT / "configs").glob("*.yaml")), ids=lambda p: p.name)
def test_config_loads_without_warnings(path):
    if "\ntransmission:" in path.read_text():
        sc, t = load_scenario(path)  # a simulation scenario
        assert sc.notes, "every shipped scenario states the values it chose"
    else:
        t = pt.load(path).transmission
        assert t.citation, "every shipped example names its source"
    assert t.warnings == []


def test_config_copy_of_the_preset_is_the_preset():
    assert (ROOT / "configs" / "ev_mst.yaml").read_text() == presets.path("ev-mst").read_text()

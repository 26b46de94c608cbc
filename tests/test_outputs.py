"""Outputs never replace an input, and are written whole or not at all (docs/yaml.md,
"Outputs")."""

from __future__ import annotations

import csv
import os
import shutil
import stat
from pathlib import Path

import pytest

from plantrain.errors import OutputError
from plantrain.output import report
from plantrain.output.cli import main
from plantrain.output.files import check_outputs, replacing

DATA = Path(__file__).parent / "data"


def test_interrupted_write_leaves_the_old_file_whole(tmp_path: Path):
    target = tmp_path / "gears.csv"
    target.write_text("the old table\n", encoding="utf-8")
    with pytest.raises(KeyboardInterrupt), replacing(target) as tmp:
        tmp.write_text("half of a new ta", encoding="utf-8")
        raise KeyboardInterrupt
    assert target.read_text(encoding="utf-8") == "the old table\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gears.csv"]


def test_cli_write_interrupted_inside_the_writer(tmp_path: Path, monkeypatch, capsys):
    target = tmp_path / "gears.csv"
    target.write_text("the old table\n", encoding="utf-8")

    def half(table, path):
        Path(path).write_text("gear,ra", encoding="utf-8")
        raise RuntimeError("the disk went away")

    monkeypatch.setattr(report, "write_gear_csv", half)
    assert main(["modes", str(DATA / "good" / "minimal.yaml"), "--csv", str(target)]) == 1
    assert target.read_text(encoding="utf-8") == "the old table\n"
    assert [p.name for p in tmp_path.iterdir()] == ["gears.csv"]
    capsys.readouterr()


def test_written_file_keeps_the_mode_of_the_one_it_replaces(tmp_path: Path, capsys):
    target = tmp_path / "gears.csv"
    target.write_text("old\n", encoding="utf-8")
    os.chmod(target, 0o640)
    assert main(["modes", "ev-mst", "--csv", str(target)]) == 0
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    rows = list(csv.reader(target.open(encoding="utf-8")))
    assert len(rows) > 5 and rows[0][0] != "old"
    fresh = tmp_path / "fresh.csv"
    assert main(["modes", "ev-mst", "--csv", str(fresh)]) == 0
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o666 & ~mask
    capsys.readouterr()


def test_an_input_reached_through_a_link_is_still_refused(tmp_path: Path):
    base = tmp_path / "base.yaml"
    shutil.copy(DATA / "good" / "minimal.yaml", base)
    (tmp_path / "alias.yaml").symlink_to(base)
    with pytest.raises(OutputError, match="the same file as"):
        check_outputs([tmp_path / "alias.yaml"], [base])
    check_outputs([tmp_path / "other.csv", None], [base])  # a new name is fine


def test_simulate_refusal_happens_before_the_run(tmp_path: Path, capsys, monkeypatch):
    """The guard runs before the simulation: a refused output costs no computing."""
    import plantrain.dynamics.simulate as sim

    def never(*args, **kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(sim, "simulate", never)
    for name in ("minimal.yaml", "scenario.yaml", "torque.csv"):
        shutil.copy(DATA / "good" / name, tmp_path / name)
    sc = tmp_path / "scenario.yaml"
    before = sc.read_bytes()
    assert main(["simulate", str(sc), "-o", str(sc)]) == 2
    assert sc.read_bytes() == before
    assert "refusing to write" in capsys.readouterr().err

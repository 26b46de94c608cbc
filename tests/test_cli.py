"""The command line: output shapes promised by the docs, and exit codes for bad arguments."""

from __future__ import annotations

import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "plantrain", *args], capture_output=True, text=True, cwd=cwd
    )


def test_matrices_json_has_the_paper_coordinates():
    out = run("matrices", "ev-mst", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["coordinates"][:4] == ["su1", "pu1", "cu1", "ru1"]
    assert len(data["coordinates"]) == 16 and len(data["K"]) == 16 and len(data["C"][0]) == 16
    assert data["groups"] == [[c] for c in data["coordinates"]]


def test_matrices_engage_reduces_and_names_groups():
    data = json.loads(run("matrices", "ev-mst", "--engage", "C_cu", "--json").stdout)
    assert len(data["coordinates"]) == 15
    assert ["su2", "cu2"] in data["groups"]


def test_modes_all_json_carries_every_state():
    out = run("modes", "ev-mst", "--all", "--json")
    data = json.loads(out.stdout)
    assert data["input"] == "su1" and data["output"] == "so2"
    assert sorted(data["elements"]) == sorted(["C_cu", "C_co", "C_ru1", "C_ru2", "C_ro1", "C_ro2"])
    assert len(data["states"]) == 2**6
    for s in data["states"]:
        assert s["engaged"] == sorted(s["engaged"])
        assert s["kind"] in ("drive", "neutral", "tie-up", "output-held")
        assert (s["ratio"] is not None) == (s["kind"] == "drive")


def test_modes_csv_of_the_8hp(tmp_path):
    csv_path = tmp_path / "gears.csv"
    out = run("modes", str(ROOT / "configs" / "zf_8hp70.yaml"), "--csv", str(csv_path))
    assert out.returncode == 0, out.stderr
    rows = csv_path.read_text().splitlines()
    assert rows[0] == "gear,engaged,ratio,ratio_exact,step"
    first = rows[1].split(",")
    assert first[:2] == ["1", "A B C"] and Fraction(first[3]) == Fraction(108, 23)


def test_draw_writes_svg(tmp_path):
    target = tmp_path / "t.svg"
    out = run("draw", "ev-mst", "--engage", "C_ru1", "--engage", "C_ro1", "-o", str(target))
    assert out.returncode == 0, out.stderr
    assert target.read_text().lstrip().startswith("<?xml")


@pytest.mark.parametrize(
    "args",
    [
        ("modes", "ev-mst", "--csv", "/nonexistent-dir/x.csv"),
        ("draw", "ev-mst", "-o", "picture.xyz"),
        ("campbell", "ev-mst", "--module", "0"),
        ("campbell", "ev-mst", "--harmonics", "0"),
        ("campbell", "ev-mst", "--speed", "6000:0"),
        ("modal", "ev-mst", "--engage", "C_ru1", "--all-gears"),
        ("matrices", "ev-mst", "--engage", "C_nope"),
    ],
)
def test_bad_arguments_exit_2_without_traceback(args, tmp_path):
    out = run(*args, cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr and "internal error" not in out.stderr


def _short_section4(tmp_path: Path, duration: float = 0.5, extra: str = "") -> Path:
    text = (ROOT / "configs" / "paper_section4.yaml").read_text()
    text = text.replace("transmission: paper_underdrive.yaml",
                        f"transmission: {ROOT / 'configs' / 'paper_underdrive.yaml'}")  # fmt: skip
    text = text.replace("duration: 25.0", f"duration: {duration}")
    text = text[: text.index("schedule:")] + "schedule:\n  - {time: 0.2, release: [], engage: []}\n"
    text += extra
    path = tmp_path / "short.yaml"
    path.write_text(text)
    return path


def test_simulate_writes_csv_with_every_body(tmp_path):
    scenario = _short_section4(tmp_path)
    csv_path = tmp_path / "run.csv"
    out = run("simulate", str(scenario), "-o", str(csv_path), "--quiet")
    assert out.returncode == 0, out.stderr
    lines = csv_path.read_text().splitlines()
    header = lines[0].split(",")
    bodies = ["su1", "pu1", "cu1", "ru1", "su2", "pu2", "cu2", "ru2"]
    assert header == ["t"] + [f"theta_{b}" for b in bodies] + [f"omega_{b}" for b in bodies] + [
        "engaged"
    ]
    assert len(lines) == 1 + 501  # 0.5 s at 1000 samples/s, both ends
    assert lines[-1].endswith(",C_ru2")


def test_simulate_bad_scenario_exits_2_with_the_line(tmp_path):
    scenario = _short_section4(tmp_path, extra="  - {time: 0.2, engage: [C_ru9]}\n")
    out = run("simulate", str(scenario), "--quiet")
    assert out.returncode == 2
    line = len(scenario.read_text().splitlines())
    assert f"short.yaml:{line}:" in out.stderr and "C_ru1" in out.stderr
    assert "Traceback" not in out.stderr
    assert run("validate", str(scenario)).returncode == 2


def test_modal_of_a_state_that_is_not_a_gear_warns_and_still_reports(capsys):
    from plantrain.output.cli import main

    assert main(["modal", "ev-mst", "--engage", "C_ru1", "--json"]) == 0
    out, err = capsys.readouterr()
    assert "C_ru1: a neutral state (2 degrees of freedom), not a gear" in err
    assert json.loads(out)["rigid_body_modes"] == 2
    assert main(["modal", "ev-mst", "--engage", "C_ru1", "--engage", "C_ro1"]) == 0
    assert "not a gear" not in capsys.readouterr().err

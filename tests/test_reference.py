"""plantrain's fast integrator against the independent solve_ivp integrator
(plantrain.dynamics.reference) on the paper's Section IV case.

Two windows, each started from plantrain's own exact state (the scenario copy gets an empty
schedule entry at the window start, so the run stops on it and its sample there is a state,
not an interpolation between records):

- reversal, 1.15–1.5 s: the train runs down and sticks (su1, T_s = 0.35 N·m, at 1.199 s),
  the torque reverses (1.25 s), su1 breaks away the other way (1.392 s) and every mesh
  crosses its 50 µm band, with rattle;
- shift, 12.4–12.9 s: the stop at 12.449 s, C_ru2 released and C_ru1 applied at 12.5 s
  (ru1 held while it moves), the break-away at 12.642 s and the traversal in the other gear.

Expected ratios from Table II's radii (written here, not taken from plantrain): ring 2 held
(first 12.5 s) gives ω_su1/ω_cu2 = 1 + 0.0597/0.0358, ring 1 held 1 + 0.0716/0.0239.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from plantrain.config.scenario import load_scenario
from plantrain.dynamics.reference import reference_solve
from plantrain.dynamics.simulate import simulate

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
WINDOWS = {"reversal": (1.15, 1.5), "shift": (12.4, 12.9)}
RATIO_SET2 = 1 + 0.0597 / 0.0358  # C_ru2 held
RATIO_SET1 = 1 + 0.0716 / 0.0239  # C_ru1 held


def _scenario(tmp_path: Path, duration: float, stop_at: float | None = None):
    """configs/paper_section4.yaml shortened to ``duration``, with an empty schedule entry at
    ``stop_at``."""
    data = yaml.safe_load((ROOT / "configs" / "paper_section4.yaml").read_text())
    data["transmission"] = str(ROOT / "configs" / "paper_underdrive.yaml")
    data["duration"] = duration
    schedule = [ev for ev in data["schedule"] if ev["time"] <= duration]
    if stop_at is not None:
        schedule.append({"time": stop_at})
    data["schedule"] = sorted(schedule, key=lambda ev: ev["time"])
    path = tmp_path / f"section4_{duration:g}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_scenario(path)


@pytest.fixture(scope="module", params=list(WINDOWS))
def window(request, tmp_path_factory):
    """(name, times, plantrain speeds, reference speeds) on the output grid of one window."""
    t0, t1 = WINDOWS[request.param]
    sc, tr = _scenario(tmp_path_factory.mktemp(request.param), t1, stop_at=t0)
    r = simulate(sc, tr)
    ref = reference_solve(sc, tr, (t0, t1), rtol=1e-9, initial=r.snapshot(t0))
    sel = (r.t >= t0 - 1e-9) & (r.t <= t1 + 1e-9)
    assert np.allclose(r.t[sel], ref.t, atol=1e-12, rtol=0)
    peak = float(np.abs(r.omega).max())  # the peak speed of the run up to the window's end
    return request.param, ref.t, r.omega[sel], ref.omega, r.bodies, peak


def test_plantrain_matches_reference(window):
    """Every body's speed within 1e-3 of the run's peak speed, at every sample of the window,
    with the file's settings (step 0.2 ms, contact refinement 5, event resolution 10); the
    same comparison over 0–3 s is in benchmarks/bench_shift.py, part (b)."""
    name, t, w_pt, w_ref, bodies, peak = window
    err = np.abs(w_pt - w_ref)
    worst, tol = float(err.max()), 1e-3 * peak
    k, j = np.unravel_index(err.argmax(), err.shape)
    over = err.max(axis=1) > tol
    assert worst <= tol, (
        f"{name}: max |ω_plantrain − ω_ref| = {worst:.4g} rad/s > {tol:.3g} (1e-3 × peak |ω|), "
        f"{bodies[j]} at t = {t[k]:.3f} s: {w_pt[k, j]:.5g} vs {w_ref[k, j]:.5g} rad/s; "
        f"{over.sum()} of {len(t)} samples over, the first at t = {t[over.argmax()]:.3f} s"
    )


def test_speed_ratio_of_the_held_set(window):
    name, t, w_pt, w_ref, bodies, _ = window
    i_in, i_out = bodies.index("su1"), bodies.index("cu2")
    held_2 = t < 12.5 - 1e-9
    checked = []
    for label, w in (("plantrain", w_pt), ("reference", w_ref)):
        moving = np.abs(w[:, i_in]) > 0.3 * np.abs(w[:, i_in]).max()
        for part, expected in ((held_2, RATIO_SET2), (~held_2, RATIO_SET1)):
            sel = moving & part
            if sel.sum() < 20:
                continue  # this window's input does not move enough in that gear
            ratio = w[sel, i_in] / w[sel, i_out]
            assert np.median(ratio) == pytest.approx(expected, rel=1e-3), (name, label)
            # rattle spreads it: 95 % of the moving samples within 2 %
            assert np.quantile(np.abs(ratio / expected - 1), 0.95) < 0.02, (name, label)
            checked.append((label, expected))
    # the reversal runs in ring 2's gear; the shift's window moves in ring 1's (it stands
    # still from 12.449 s to the shift)
    gears = {"reversal": [RATIO_SET2], "shift": [RATIO_SET1]}[name]
    assert checked == [(label, g) for label in ("plantrain", "reference") for g in gears], checked


def test_breakaway_from_rest(tmp_path):
    """From rest, su1 is held until the sine torque reaches T_s, at asin(T_s/A)/(2πf): the
    reference to its root finding, plantrain to its event resolution h/2^N."""
    sc, tr = _scenario(tmp_path, 0.15)
    t_break = math.asin(0.35 / 1.0) / (2 * math.pi * 0.4)
    ref = reference_solve(sc, tr, (0.0, 0.15))
    r = simulate(sc, tr)
    slips = [(t, kind) for t, kind, _ in ref.events if kind == "slip"]
    assert len(slips) == 1 and slips[0][0] == pytest.approx(t_break, abs=1e-9)
    t_pt = [t for t, kind, _ in r.events if kind == "slip"]
    assert len(t_pt) == 1 and abs(t_pt[0] - t_break) <= sc.step / 2**sc.event_resolution

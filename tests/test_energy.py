"""The simulation's energy account, runs that grow non-finite, and the numba cache.

Expected values are derived here, independently of plantrain's formulas:

- an ideal engagement of two free inertias keeps I₁ω₁ + I₂ω₂ and loses ½·I₁I₂/(I₁+I₂)·Δω²;
  engaged at t = 0 the account starts from the energy before that loss;
- two inertias on a shaft of stiffness k and damping c: the relative motion is the damped
  oscillator μẍ + cẋ + kx = 0 (μ = I₁I₂/(I₁+I₂)), x(t) = Δω/ω_d·e^(−ζωt)·sin(ω_d·t), so
  the energy dissipated by t is ½μΔω² − ½μẋ² − ½kx²;
- the same shaft under a ramp torque, against scipy's DOP853 at rtol 1e-12 on the equations
  written here, with the source work ∫τ·ω_a dt and the damping ∫c·(ω_a − ω_b)² dt as two more
  states;
- aerodynamic drag I·ω̇ = −c·ω² (ω > 0): ω(t) = ω₀/(1 + c·ω₀·t/I), per body, or for the
  merged pair with I = I₁ + I₂ and c = c₁ + c₂.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from plantrain import examples
from plantrain.config.scenario import load_scenario
from plantrain.dynamics import kernel as _kernel
from plantrain.dynamics import levels as _levels
from plantrain.dynamics.arrays import (
    N_COUNTS,
    N_ENERGY,
    STATUS_NONFINITE,
    BankArrays,
    Drags,
    Forcing,
    Linear,
    Meshes,
    Settings,
    Slips,
    Tally,
)
from plantrain.dynamics.simulate import simulate
from plantrain.errors import ModelError
from plantrain.output.cli import main

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
I1, I2 = 0.02, 0.05
MU = I1 * I2 / (I1 + I2)


def _write(tmp_path: Path, transmission: dict, scenario: dict) -> Path:
    (tmp_path / "train.yaml").write_text(yaml.safe_dump(transmission, sort_keys=False))
    data = {"title": "test", "transmission": "train.yaml", **scenario}
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _run(tmp_path: Path, transmission: dict, scenario: dict):
    sc, t = load_scenario(_write(tmp_path, transmission, scenario))
    return simulate(sc, t)


def _loss_sum(e: dict) -> float:
    return e["damping"] + e["clutch_slip"] + e["friction"] + e["drag"] + e["impacts"]


# --------------------------------------------------------------------------- t = 0 impacts


@pytest.mark.parametrize("how", ["initial_engaged", "schedule"])
def test_an_ideal_clutch_closed_at_t0_books_its_impact(tmp_path, how):
    """Engaging two shafts at different speeds at t = 0: the account starts from the energy
    before the impact, and the impact is booked, so the balance closes."""
    w1, w2 = 30.0, -4.0
    scenario = {"duration": 0.05, "step": 1e-4, "initial_speeds": {"a": w1, "b": w2}}
    if how == "initial_engaged":
        scenario["initial_engaged"] = ["C"]
    else:
        scenario["schedule"] = [{"time": 0.0, "engage": ["C"]}]
    e = _run(tmp_path, examples.two_inertias(I1, I2), scenario).energy
    before = 0.5 * I1 * w1**2 + 0.5 * I2 * w2**2
    loss = 0.5 * MU * (w1 - w2) ** 2
    assert e["stored_initial"] == pytest.approx(before, rel=1e-12)
    assert e["impacts"] == pytest.approx(loss, rel=1e-12)
    assert e["stored_final"] == pytest.approx(before - loss, rel=1e-12)
    assert abs(e["balance_error"]) < 1e-9 * before


def _ring_train() -> dict:
    """One simple set, sun on the input, carrier on the output, a ring brake."""
    return examples.simple_set(
        brakes=["r"],
        radii={"sun": 0.02, "planet": 0.015, "ring": 0.05},
        inertias={"s": 1e-3, "p": 2e-4, "c": 4e-3, "r": 6e-3},
        sun_planet={"stiffness": 1e5, "damping": 2.0, "backlash": 0.0},
        set_id="g",
    )


def test_a_brake_on_a_spinning_ring_at_t0_books_its_impact(tmp_path):
    """The whole set spinning at 10 rad/s, ring brake applied at t = 0: the ring's kinetic
    energy ½·I_r·ω² is the impact; the rest rings down through the mesh damping."""
    w = 10.0
    scenario = {
        "duration": 0.05,
        "step": 1e-4,
        "initial_engaged": ["B_r"],
        "initial_speeds": {"s": w, "p": w, "c": w, "r": w},
    }
    e = _run(tmp_path, _ring_train(), scenario).energy
    before = 0.5 * w**2 * (1e-3 + 3 * 2e-4 + 4e-3 + 6e-3)
    assert e["stored_initial"] == pytest.approx(before, rel=1e-12)
    assert e["impacts"] == pytest.approx(0.5 * 6e-3 * w**2, rel=1e-12)
    assert e["damping"] > 0.0
    assert abs(e["balance_error"]) < 1e-9 * before


# --------------------------------------------------------------------------- exact damping


@pytest.mark.parametrize("resolution", [10, 1], ids=["levels=10", "levels=1"])
@pytest.mark.parametrize("wh", [2 * np.pi, 10.0], ids=["wh=2pi", "wh=10"])
def test_damping_of_a_stiff_shaft_at_a_long_step(tmp_path, wh, resolution):
    """A lightly damped shaft mode stepped at ω·h = 2π (each step ends on the same phase:
    a trapezoid rule books the peak power) and at ω·h = 10: the dissipated energy is the
    damped oscillator's, and the balance closes. With 10 levels the finest step is short
    (its energy rows from Taylor series, then doubled), with one it is h/2, ω·h/2 ≥ π (Van
    Loan's exponential)."""
    h, dw, zeta, n_steps = 0.01, 10.0, 5e-4, 100
    w = wh / h
    k, c = MU * w * w, 2 * zeta * MU * w
    r = _run(
        tmp_path,
        examples.two_inertias(I1, I2, clutch=False, stiffness=k, damping=c),
        {"duration": n_steps * h, "step": h, "sample_rate": 1 / h,
         "event_resolution": resolution, "contact_refinement": 1,
         "initial_speeds": {"a": dw, "b": 0.0}},
    )  # fmt: skip
    e = r.energy
    T = n_steps * h
    wd = w * np.sqrt(1 - zeta**2)
    decay = np.exp(-zeta * w * T)
    x = dw / wd * decay * np.sin(wd * T)
    xd = dw * decay * (np.cos(wd * T) - zeta * w / wd * np.sin(wd * T))
    lost = 0.5 * MU * dw**2 - 0.5 * MU * xd**2 - 0.5 * k * x**2
    assert lost > 0.2 * 0.5 * MU * dw**2  # a real part of the energy goes
    assert e["damping"] == pytest.approx(lost, rel=1e-9)
    assert abs(e["balance_error"]) < 1e-10 * e["stored_initial"]


def test_energy_rows_doubled_from_a_short_step_match_those_of_the_long_step():
    """The energy rows of a level reached by doubling from the finest step (Taylor series
    there) against those of the same step computed directly (Van Loan's exponential), for
    a stiff, damped 3-body chain with one free rigid mode (ω·h = 13 at the longest step); and
    the step matrices too. Ten doublings round to ~1e-12 of the largest entry."""
    m = np.array([0.02, 0.003, 0.05])
    k1, k2 = 4e5, 1e5
    K = np.array([[k1, -k1, 0.0], [-k1, k1 + k2, -k2], [0.0, -k2, k2]])
    C = 1e-4 * K + np.diag([0.01, 0.0, 0.0])
    h, count = 1e-3, 10
    steps, forms = _levels.levels(K, C, 1 / m, h / 2**count, count)
    for level in (0, 4, 7):
        s_direct, f_direct = _levels.levels(K, C, 1 / m, h / 2**level, 0)
        assert np.abs(forms[level] - f_direct[0]).max() <= 1e-11 * np.abs(f_direct[0]).max()
        assert np.abs(steps[level] - s_direct[0]).max() <= 1e-11 * np.abs(s_direct[0]).max()


def test_a_ramp_torque_on_a_stiff_shaft_against_a_fine_reference(tmp_path):
    """A torque ramp on a, the shaft mode at ω·h = 10: source work, damping and the final
    state against DOP853 at rtol 1e-12 on the two-body equations."""
    h, zeta = 0.01, 2e-3
    w = 10.0 / h
    k, c = MU * w * w, 2 * zeta * MU * w
    t0, t1, tau1, T = 0.2, 0.7, 3.0, 1.0
    r = _run(
        tmp_path,
        examples.two_inertias(I1, I2, clutch=False, stiffness=k, damping=c),
        {"duration": T, "step": h, "sample_rate": 1 / h,
         "initial_speeds": {"a": 2.0, "b": 1.0},
         "torques": [{"type": "ramp", "body": "a", "start": t0, "end": t1,
                      "initial": 0.0, "final": tau1}]},
    )  # fmt: skip

    def rhs(t, y):
        ta, tb, wa, wb, _, _ = y
        tau = tau1 * min(max((t - t0) / (t1 - t0), 0.0), 1.0)
        spring = k * (ta - tb) + c * (wa - wb)
        return [wa, wb, (tau - spring) / I1, spring / I2, tau * wa, c * (wa - wb) ** 2]

    ref = solve_ivp(rhs, (0.0, T), [0, 0, 2.0, 1.0, 0, 0], method="DOP853", rtol=1e-12,
                    atol=1e-14, max_step=1e-4, t_eval=r.t)  # fmt: skip
    e = r.energy
    assert e["source_work"] == pytest.approx(ref.y[4, -1], rel=1e-7)
    assert e["damping"] == pytest.approx(ref.y[5, -1], rel=1e-7)
    np.testing.assert_allclose(r.omega[:, 0], ref.y[2], rtol=0, atol=1e-8 * np.abs(ref.y[2]).max())
    assert abs(e["balance_error"]) < 1e-10 * e["source_work"]


def test_every_loss_of_a_lossy_run_closes_the_balance(tmp_path):
    """Damped meshes and shafts, Coulomb and viscous friction, a vehicle with rolling
    resistance and drag, a friction clutch that fills, slips, locks and releases, a brake
    applied on a turning ring: the account closes to rounding (drag is held over each step,
    and its work booked as the held torque times the angle turned)."""
    mesh = {"stiffness": 1e5, "damping": 5.0, "backlash": 1e-4}
    train = _ring_train()
    train["planetary_sets"][0]["meshes"] = {"sun_planet": dict(mesh), "ring_planet": dict(mesh)}
    train["bodies"].append({"id": "out", "kind": "shaft", "inertia": 5e-3})
    train["output"] = "out"
    train["shafts"] = [{"id": "k_out", "between": ["c", "out"], "stiffness": 200.0,
                        "damping": 0.05}]  # fmt: skip
    train["clutches"] = [{"id": "C_rc", "between": ["r", "c"]}]
    r = _run(
        tmp_path,
        train,
        {
            "duration": 0.6,
            "step": 1e-4,
            "initial_engaged": ["B_r"],
            "initial_speeds": {"s": 20.0},
            "torques": [{"type": "sine", "body": "s", "amplitude": 3.0, "frequency": 3.0,
                         "offset": 1.0}],
            "friction": [{"body": "s", "static": 0.3, "viscous": 0.002}],
            "loads": [
                {"type": "vehicle", "body": "out", "inertia": 0.05, "rolling": 0.5,
                 "aero": 1e-4},
                {"type": "viscous", "body": "out", "coefficient": 0.01},
            ],
            "elements": {"C_rc": {"model": "friction", "capacity": 4.0, "fill_time": 0.05,
                                  "release_time": 0.02}},
            "schedule": [
                {"time": 0.2, "release": ["B_r"], "engage": ["C_rc"]},
                {"time": 0.4, "release": ["C_rc"], "engage": ["B_r"]},
            ],
        },
    )  # fmt: skip
    e = r.energy
    assert e["damping"] > 0.1 and e["clutch_slip"] > 0.1 and e["drag"] > 0 and e["impacts"] > 0
    assert abs(e["balance_error"]) < 1e-9 * e["source_work"]


# --------------------------------------------------------------------------- drag


@pytest.mark.parametrize("shaft", [None, {"stiffness": 2e3, "damping": 0.5}],
                         ids=["rigid", "shaft"])  # fmt: skip
def test_a_strong_clutch_locks_at_its_slip_zero_within_the_finest_step(tmp_path, shaft):
    """A friction clutch engaged (fill time 0) at a slip of 1 rad/s with a capacity that
    stops the slip within 0.3 of the finest step: the step is not taken past the zero with
    the friction torque still on (a negative slip loss, then a lock-up impact); the clutch
    locks at the zero itself. Without the shaft the zero is at μ·Δω/capacity and the slip
    loss all of ½μΔω²; with it, the zero of a run with 16 times finer events."""
    h, levels, w0, t_on = 1e-4, 10, 1.0, 1e-3
    fine = h / 2**levels
    cap = MU * w0 / (0.3 * fine)
    scenario = {
        "duration": 2e-3, "step": h, "event_resolution": levels,
        "initial_speeds": {"a": w0, "b": 0.0},
        "schedule": [{"time": t_on, "engage": ["C"]}],
        "elements": {"C": {"model": "friction", "capacity": float(cap), "fill_time": 0.0}},
    }  # fmt: skip
    r = _run(tmp_path, examples.two_inertias(I1, I2, **(shaft or {})), scenario)
    e = r.energy
    scale = e["stored_initial"]
    assert e["clutch_slip"] >= -1e-12 * scale
    assert e["impacts"] <= 1e-9 * scale
    assert abs(e["balance_error"]) < 1e-10 * scale  # Δq rounding times the capacity
    locks = [t for t, kind, what in r.events if kind == "lock" and what == "C"]
    assert locks, r.events
    if shaft is None:
        assert e["clutch_slip"] == pytest.approx(0.5 * MU * w0**2, rel=1e-9)
        zero = t_on + MU * w0 / cap
    else:
        finer = _run(
            tmp_path,
            examples.two_inertias(I1, I2, **(shaft or {})),
            {**scenario, "event_resolution": levels + 4},
        )
        zero = [t for t, kind, what in finer.events if kind == "lock" and what == "C"][0]
    assert 0.0 <= locks[0] - zero < 1e-2 * fine  # just past it (``zero._AIM``)


@pytest.mark.parametrize("engaged", [False, True], ids=["apart", "clutched"])
def test_aerodynamic_drag_on_two_bodies(tmp_path, engaged):
    """A vehicle load with drag on each shaft: each slows as ω₀/(1 + c·ω₀·t/I), or, clutched
    together, as one body with the inertias and the coefficients summed."""
    ca, cb, wa, wb, T, h = 2e-4, 5e-4, 100.0, 60.0, 0.2, 1e-5
    va, vb = 0.01, 0.03  # the vehicle inertias, added to the bodies'
    scenario = {
        "duration": T,
        "step": h,
        "sample_rate": 1000,
        "initial_speeds": {"a": wa, "b": wb},
        "loads": [
            {"type": "vehicle", "body": "a", "inertia": va, "aero": ca},
            {"type": "vehicle", "body": "b", "inertia": vb, "aero": cb},
        ],
    }
    if engaged:
        scenario["initial_engaged"] = ["C"]
    r = _run(tmp_path, examples.two_inertias(I1, I2), scenario)
    ia, ib = I1 + va, I2 + vb
    t = r.t
    if engaged:
        w0 = (ia * wa + ib * wb) / (ia + ib)
        expect_a = expect_b = w0 / (1 + (ca + cb) * w0 * t / (ia + ib))
    else:
        expect_a = wa / (1 + ca * wa * t / ia)
        expect_b = wb / (1 + cb * wb * t / ib)
    # the drag torque is held over each step: the error is O(h), ~1e-5 relative here
    np.testing.assert_allclose(r.speed("a"), expect_a, rtol=1e-4)
    np.testing.assert_allclose(r.speed("b"), expect_b, rtol=1e-4)
    e = r.energy
    assert e["drag"] == pytest.approx(e["stored_initial"] - e["stored_final"] - e["impacts"],
                                      rel=1e-10)  # fmt: skip
    assert e["drag"] > 0.1 * e["stored_initial"]


# --------------------------------------------------------------------------- non-finite runs


@pytest.mark.parametrize("what", ["torque", "speed"])
def test_a_run_that_overflows_is_a_model_error(tmp_path, capsys, what):
    """Finite inputs whose run overflows (a torque of 1e300 N·m, a speed of 1e200 rad/s):
    exit 2 naming the time and the body, no numpy warning."""
    scenario = {"duration": 0.01, "step": 1e-4, "initial_speeds": {"a": 1.0, "b": 0.0}}
    if what == "torque":
        scenario["torques"] = [{"type": "constant", "body": "b", "value": 1e300}]
    else:
        scenario["initial_speeds"] = {"a": 1.0, "b": 1e200}
    path = _write(
        tmp_path,
        examples.two_inertias(I1, I2, clutch=False, stiffness=100.0, damping=0.1),
        scenario,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = main(["simulate", str(path), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "the run became non-finite at t = " in err
    assert "body 'b'" in err
    assert "hint:" in err
    sc, t = load_scenario(path)
    with pytest.raises(ModelError):
        simulate(sc, t)


def test_the_compiled_loop_stops_at_the_first_step_that_is_not_finite():
    """A free body at 1.7e308 rad/s pushed on: the step's speed overflows. The loop stops
    there (STATUS_NONFINITE), names the speed (index n + 0 of the state) and keeps the last
    finite state; the step's end is returned as the position."""
    h, levels, nh = 0.1, 4, 10
    kr, cr, minv = np.zeros((1, 1)), np.zeros((1, 1)), np.array([1.0])
    steps, forms = (a[None] for a in _levels.levels(kr, cr, minv, h / 2**levels, levels))
    x = np.array([0.0, 1.7e308])
    fault = np.full(1, 7, dtype=np.int64)
    status, P, _, _ = _kernel.run(
        x, 0, nh << levels, 0, np.zeros(0, dtype=np.int64), False,
        BankArrays(np.array([0], dtype=np.int64), steps, np.zeros((1, 1)),
                   np.zeros((1, 0, 2)), np.zeros((1, 0)), forms, np.zeros((1, 1, 2))),
        Forcing(np.full((nh + 1, 1), 1e308), np.zeros((nh + 1, 0)), np.zeros((nh + 1, 0)),
                np.zeros((nh + 1, 1)), np.zeros((nh + 1, 0))),
        Meshes(np.zeros((0, 1)), np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0)),
        Slips(np.zeros((0, 1)), np.zeros(0), np.zeros(0)),
        Drags(np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((0, 0))),
        Linear(kr, cr, np.zeros(1), minv, 1.0),
        Settings(h, 0, (1 << levels) * 10**6, 0),
        Tally(np.zeros((4, 2)), np.zeros(4), np.zeros(N_ENERGY),
              np.zeros(N_COUNTS, dtype=np.int64), np.zeros(0), fault),
        np.zeros(1),  # lead, given as the simulation gives it (one compiled specialization)
    )  # fmt: skip
    assert status == STATUS_NONFINITE and P == 1 << levels
    assert fault[0] == 1
    assert x.tolist() == [0.0, 1.7e308]


# --------------------------------------------------------------------------- numba cache

_NO_LOCATOR = r"""
import os, sys
from numba.core import caching

original = caching._CacheLocator.ensure_cache_path

def refuse(self):
    # the package folder and the home directory are read-only: only the temporary
    # folder given as TMPDIR can be written
    path = self.get_cache_path()
    if not path.startswith(os.environ["TMPDIR"]):
        raise PermissionError(13, "Permission denied", path)
    return original(self)

caching._CacheLocator.ensure_cache_path = refuse
import numpy as np
from plantrain.dynamics import kernel as _kernel
pattern = np.array([1, -1, 0], dtype=np.int64)
print(_kernel._code(pattern))
"""


def test_kernels_compile_without_a_writable_cache_place(tmp_path):
    """numba finds no writable place for its cache (package folder and home read-only): the
    kernels cache in a temporary folder instead, with one note on stderr."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(TMPDIR=str(tmp_path), HOME=str(tmp_path.parent / "no-such-home"))
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", _NO_LOCATOR], env=env, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(2 * 1 + 0 * 3 + 1 * 9)]
    notes = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(notes) == 1 and "cache" in notes[0], done.stderr
    cached = list(tmp_path.rglob("*.nbi"))
    assert any("_code" in p.name for p in cached), cached

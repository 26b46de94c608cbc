"""The time simulation (plantrain.dynamics.simulate) against closed forms written out in the tests.

Every expected value is derived here, not by plantrain's formulas:

- stored energy ½Σ count·I·ω² + ½Σ n·k·δ² (backlash meshes: ½·n·k·(|δ| − b)² beyond the
  band) + ½Σ k_shaft·twist², with the mesh rows of a simple set typed below from the
  docs' convention δ = r_a(θ_a − θ_c) ± r_b(θ_b − θ_c):
  sun–planet  δ = r_s(θ_s − θ_c) + r_p(θ_p − θ_c),
  ring–planet δ = r_r(θ_r − θ_c) − r_p(θ_p − θ_c);
- an ideal lock of two free inertias: momentum I₁ω₁ + I₂ω₂ is kept, the kinetic energy
  ½·I₁I₂/(I₁+I₂)·(ω₁ − ω₂)² is lost;
- a slipping friction clutch of capacity T_c between free inertias: constant decelerations
  T_c/I₁ and T_c/I₂, so t_slip = Δω / (T_c (1/I₁ + 1/I₂)), the same loss as an ideal lock;
  once locked, it carries I₂/(I₁+I₂) of a torque τ applied to I₁;
- Coulomb friction T_s on a body: at rest while |τ| ≤ T_s, else (τ − T_s·sign)/I; for a
  sine torque A·sin(2πft) on a body whose I/k_v is short, a stop of 2·asin(T_s/A)/(2πf)
  around each zero of the torque;
- spring–mass oscillators (a body on a torsion spring to ground) before, during (as one
  merged body) and after an ideal clutch engagement;
- the paper's Section IV ratios 1 + r_ring/r_sun of its two sets (Table II radii).

The energy identity checked from the samples needs the samples to sit on integration steps,
so those runs use ``sample_rate = 1/(2·step)`` (a record every step) and soft meshes
(ω_max·step ≈ 1e-3): linear interpolation between records then errs by ~(ω·step)²/4.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from plantrain import ConfigError, examples
from plantrain.config.scenario import load_scenario
from plantrain.dynamics.simulate import build_model, simulate, simulate_model

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]

# --------------------------------------------------------------------------- helpers


def _run(tmp_path: Path, transmission: dict, scenario: dict):
    """Write both files into tmp_path, load the scenario and simulate it."""
    (tmp_path / "train.yaml").write_text(yaml.safe_dump(transmission, sort_keys=False))
    data = {"title": "test", "transmission": "train.yaml", **scenario}
    (tmp_path / "scenario.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    sc, t = load_scenario(tmp_path / "scenario.yaml")
    return simulate(sc, t)


def _index(r) -> dict[str, int]:
    return {b: i for i, b in enumerate(r.bodies)}


_LOSS_KEYS = ("damping", "clutch_slip", "friction", "drag", "impacts")


def _dissipated(e: dict) -> float:
    """Every loss term; a missing one is a KeyError, not a zero."""
    return sum(e[k] for k in _LOSS_KEYS)


def _slip(e: dict) -> float:
    """The slip losses: of friction clutches and brakes, and of the bodies' friction."""
    return e["clutch_slip"] + e["friction"]


# A simple set: input shaft → sun, carrier → output shaft, a ring brake and a ring–carrier
# clutch. Radii fit (r_r = r_s + 2 r_p).
RS, RP, RR = 0.02, 0.015, 0.05
NPL = 3
INERTIA = {"in": 2e-3, "s": 1e-3, "p": 2e-4, "c": 4e-3, "r": 6e-3, "out": 5e-3}
KIND = {"in": "shaft", "s": "sun", "p": "planet", "c": "carrier", "r": "ring", "out": "shaft"}


def _planetary(k=1e3, c=0.0, ks=5.0, cs=0.0, backlash=0.0) -> dict:
    mesh = {"stiffness": k, "damping": c, "backlash": backlash}
    return {
        "title": "one simple set between two shafts",
        "citation": "test",
        "input": "in",
        "output": "out",
        "bodies": [{"id": b, "kind": KIND[b], "inertia": i} for b, i in INERTIA.items()],
        "planetary_sets": [
            {
                "id": "g",
                "carrier": "c",
                "members": {"sun": "s", "planet": "p", "ring": "r"},
                "planets": NPL,
                "radii": {"sun": RS, "planet": RP, "ring": RR},
                "meshes": {"sun_planet": dict(mesh), "ring_planet": dict(mesh)},
            }
        ],
        "shafts": [
            {"id": "k_in", "between": ["in", "s"], "stiffness": ks, "damping": cs},
            {"id": "k_out", "between": ["c", "out"], "stiffness": ks, "damping": cs},
        ],
        "clutches": [{"id": "C_rc", "between": ["r", "c"]}],
        "brakes": [{"id": "B_r", "body": "r"}],
    }


def _mesh_deflections(r, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(sun–planet, ring–planet) deflections of the samples x (angles, or speeds for rates)."""
    ix = _index(r)
    s, p, c, ring = (x[:, ix[b]] for b in ("s", "p", "c", "r"))
    return RS * (s - c) + RP * (p - c), RR * (ring - c) - RP * (p - c)


def _masses(r) -> np.ndarray:
    return np.array([INERTIA[b] * (NPL if b == "p" else 1) for b in r.bodies])


def _stored(r, k: float, ks: float, b, extra_inertia: dict | None = None) -> np.ndarray:
    """Stored energy of every sample of the simple-set train; b is one half band for both
    meshes or a (sun–planet, ring–planet) pair."""
    bands = tuple(b) if isinstance(b, (tuple, list)) else (b, b)
    ix = _index(r)
    m = _masses(r)
    for body, inertia in (extra_inertia or {}).items():
        m[ix[body]] += inertia
    kinetic = 0.5 * np.sum(m * r.omega**2, axis=1)
    springs = 0.0
    for d, band in zip(_mesh_deflections(r, r.theta), bands):
        springs = springs + 0.5 * NPL * k * np.maximum(np.abs(d) - band, 0.0) ** 2
    th = r.theta
    springs = springs + 0.5 * ks * (th[:, ix["in"]] - th[:, ix["s"]]) ** 2
    springs = springs + 0.5 * ks * (th[:, ix["c"]] - th[:, ix["out"]]) ** 2
    return kinetic + springs


def _events(r, kind: str, detail: str | None = None) -> list[float]:
    return [t for t, k, d in r.events if k == kind and (detail is None or d.startswith(detail))]


# --------------------------------------------------------------------------- 1. energy


@pytest.mark.parametrize(
    "in_train, override, bands",
    [
        (0.0, None, (0.0, 0.0)),
        (1e-3, None, (1e-3, 1e-3)),
        (0.0, {"default": 1e-3, "g.ring_planet": 5e-4}, (1e-3, 5e-4)),
    ],
    ids=["no-backlash", "backlash", "scenario-backlash-override"],
)
def test_free_undamped_train_keeps_its_energy(tmp_path, in_train, override, bands):
    """No damping, friction or torque: ½ΣIω² + spring energy is constant over the run."""
    k, ks, h = 1e3, 5.0, 1e-5
    speeds = {"in": 10.0, "s": -5.0, "p": 20.0, "c": 3.0, "r": 0.0, "out": -2.0}
    scenario = {"duration": 0.3, "step": h, "sample_rate": 1 / (2 * h), "initial_speeds": speeds}
    if override:
        scenario["backlash"] = override
    r = _run(tmp_path, _planetary(k=k, ks=ks, backlash=in_train), scenario)
    ix = _index(r)
    for body, w in speeds.items():
        assert r.omega[0, ix[body]] == pytest.approx(w)
    e = _stored(r, k, ks, bands)
    e0 = 0.5 * sum(INERTIA[b] * (NPL if b == "p" else 1) * w**2 for b, w in speeds.items())
    assert e[0] == pytest.approx(e0, rel=1e-12)
    assert np.max(np.abs(e / e0 - 1)) < 1e-6
    assert r.energy["stored_initial"] == pytest.approx(e0, rel=1e-12)
    assert r.energy["stored_final"] == pytest.approx(e0, rel=1e-8)
    assert abs(r.energy["balance_error"]) < 1e-8 * e0
    for d, band in zip(_mesh_deflections(r, r.theta), bands):
        if band:  # the run really went through the dead band and back into contact
            assert np.any(np.abs(d) < band) and np.any(np.abs(d) > band)


SOURCE = {"type": "sine", "body": "in", "amplitude": 3.0, "frequency": 3.0, "offset": 1.0}
CAP, FILL, RELEASE = 4.0, 0.05, 0.02


def _lossy_run(tmp_path, backlash: float, h: float):
    """Damped meshes and shafts, Coulomb + viscous friction on the input, a vehicle with
    rolling resistance and drag, a viscous load, and a friction clutch that slips in and out."""
    return _run(
        tmp_path,
        _planetary(k=1e5, c=5.0, ks=200.0, cs=0.05, backlash=backlash),
        {
            "duration": 1.0,
            "step": h,
            "sample_rate": 1 / (2 * h),
            "initial_engaged": ["B_r"],
            "initial_speeds": {"in": 20.0},
            "torques": [SOURCE],
            "friction": [{"body": "in", "static": 0.3, "viscous": 0.002}],
            "loads": [
                {"type": "vehicle", "body": "out", "inertia": 0.05, "rolling": 0.5, "aero": 1e-4},
                {"type": "viscous", "body": "out", "coefficient": 0.01},
            ],
            "elements": {
                "C_rc": {
                    "model": "friction",
                    "capacity": CAP,
                    "fill_time": FILL,
                    "release_time": RELEASE,
                }
            },
            "schedule": [
                {"time": 0.3, "release": ["B_r"], "engage": ["C_rc"]},
                {"time": 0.7, "release": ["C_rc"], "engage": ["B_r"]},
            ],
        },
    )


@pytest.mark.parametrize("backlash", [0.0, 1e-4], ids=["no-backlash", "backlash"])
def test_energy_balance_with_losses(tmp_path, backlash):
    """source work = stored_final − stored_initial + every loss, 1e-3 of the source work
    asserted; the balance error the result reports is that difference, every term in it."""
    r = _lossy_run(tmp_path, backlash, 1e-4)
    e = r.energy
    assert e["source_work"] > 10.0 and _slip(e) > 1.0 and e["damping"] > 1.0 and e["drag"] > 0
    closing = e["source_work"] - (e["stored_final"] - e["stored_initial"] + _dissipated(e))
    assert abs(closing) < 1e-3 * e["source_work"]
    assert closing == pytest.approx(e["balance_error"], abs=1e-9 * e["source_work"])


def test_energy_terms_from_the_samples(tmp_path):
    """Each term of r.energy against the same integral taken over the samples (trapezoid),
    with the torques, capacities and damping rows written here; and the balance closed
    from the samples alone (impact losses aside)."""
    k, c, ks, cs = 1e5, 5.0, 200.0, 0.05
    r = _lossy_run(tmp_path, 0.0, 1e-4)
    e, t, om = r.energy, r.t, r.omega
    ix = _index(r)
    w = {b: om[:, ix[b]] for b in r.bodies}
    trap = np.trapezoid if hasattr(np, "trapezoid") else np.trapz  # noqa: NPY201

    tau = SOURCE["offset"] + SOURCE["amplitude"] * np.sin(2 * np.pi * SOURCE["frequency"] * t)
    source = trap(tau * w["in"], t)
    assert e["source_work"] == pytest.approx(source, rel=1e-3)

    drag = trap(1e-4 * np.abs(w["out"]) ** 3, t)
    assert e["drag"] == pytest.approx(drag, rel=1e-3)

    on = np.clip((t - 0.3) / FILL, 0, 1)
    off = np.clip(1 - (t - 0.7) / RELEASE, 0, 1)
    cap = np.where(t < 0.3, 0.0, np.where(t < 0.7, CAP * on, CAP * off))
    clutch = trap(cap * np.abs(w["r"] - w["c"]), t)
    body = trap(0.3 * np.abs(w["in"]) + 0.5 * np.abs(w["out"]), t)  # a stuck body has ω = 0
    assert e["clutch_slip"] == pytest.approx(clutch, rel=1e-3)
    assert e["friction"] == pytest.approx(body, rel=1e-3)

    sp, rp = _mesh_deflections(r, om)
    power = NPL * c * (sp**2 + rp**2)
    power += cs * ((w["in"] - w["s"]) ** 2 + (w["c"] - w["out"]) ** 2)
    power += 0.002 * w["in"] ** 2 + 0.01 * w["out"] ** 2
    damping = trap(power, t)
    assert e["damping"] == pytest.approx(damping, rel=1e-3)

    stored = _stored(r, k, ks, 0.0, {"out": 0.05})
    assert e["stored_initial"] == pytest.approx(stored[0], rel=1e-9)
    assert e["stored_final"] == pytest.approx(stored[-1], rel=1e-6)

    closing = source - (stored[-1] - stored[0] + damping + clutch + body + drag + e["impacts"])
    assert abs(closing) < 1e-3 * source


# --------------------------------------------------------------------------- 2. ideal lock


@pytest.mark.parametrize("w1, w2", [(100.0, -20.0), (-30.0, 50.0), (40.0, 0.0)])
def test_ideal_lock_conserves_momentum(tmp_path, w1, w2):
    i1, i2, t1, h = 0.02, 0.05, 0.05, 1e-4
    r = _run(
        tmp_path,
        examples.two_inertias(i1, i2),
        {
            "duration": 0.2,
            "step": h,
            "initial_speeds": {"a": w1, "b": w2},
            "schedule": [{"time": t1, "engage": ["C"]}],
        },
    )
    a, b = r.speed("a"), r.speed("b")
    before, after = r.t < t1 - 1e-9, r.t >= t1 - 1e-9
    np.testing.assert_allclose(a[before], w1, rtol=1e-12)
    np.testing.assert_allclose(b[before], w2, rtol=1e-12)
    common = (i1 * w1 + i2 * w2) / (i1 + i2)
    np.testing.assert_allclose(a[after], common, rtol=1e-10)
    np.testing.assert_allclose(b[after], common, rtol=1e-10)
    loss = 0.5 * i1 * i2 / (i1 + i2) * (w1 - w2) ** 2
    assert r.energy["impacts"] == pytest.approx(loss, rel=1e-10)
    assert r.energy["stored_final"] == pytest.approx(
        0.5 * i1 * w1**2 + 0.5 * i2 * w2**2 - loss, rel=1e-10
    )
    assert _events(r, "engage") == [pytest.approx(t1)]
    assert _events(r, "impact") == [pytest.approx(t1)]
    # angles stay continuous through the lock: each body keeps its angle, then moves at ω_c
    th = r.theta[:, _index(r)["a"]]
    expected_a = np.where(r.t < t1, w1 * r.t, w1 * t1 + common * (r.t - t1))
    np.testing.assert_allclose(th, expected_a, atol=1e-9 * abs(w1 * 0.2) + 1e-12)


# --------------------------------------------------------------------------- 3. friction clutch


I1, I2, TC, W0, T1, T_DRIVE = 0.02, 0.05, 5.0, 100.0, 0.1, 0.5
T_SLIP = W0 / (TC * (1 / I1 + 1 / I2))  # 0.2857 s
W_COMMON = I1 * W0 / (I1 + I2)


def _clutch_run(tmp_path, drive=None, h=1e-4, capacity=TC, mu=1.0, fill=0.0, on="a"):
    sc = {
        "duration": 0.7,
        "step": h,
        "initial_speeds": {"a": W0, "b": 0.0},
        "elements": {"C": {"model": "friction", "capacity": capacity, "mu": mu, "fill_time": fill}},
        "schedule": [{"time": T1, "engage": ["C"]}],
    }
    if drive is not None:
        sc["torques"] = [{"type": "step", "body": on, "time": T_DRIVE, "after": drive}]
    return _run(tmp_path, examples.two_inertias(I1, I2), sc)


@pytest.mark.parametrize(
    "capacity, mu, fill",
    [(TC, 1.0, 0.0), (2 * TC, 0.5, 0.0), (TC, 1.0, 0.1)],
    ids=["capacity", "mu-halves-capacity", "fill-ramp"],
)
def test_friction_clutch_slip_time_and_loss(tmp_path, capacity, mu, fill):
    """Slip under the capacity T_c = μ·capacity, ramped over fill_time: the torque impulse
    J(s) = ∫cap = T_c·s²/(2·fill) during the ramp, T_c·(s − fill/2) after; I₁ at ω₀ − J/I₁,
    I₂ at J/I₂; lock when J = ω₀/(1/I₁ + 1/I₂) (after the ramp here)."""
    h = 1e-4
    tc = mu * capacity
    assert tc == TC
    t_slip = fill / 2 + T_SLIP
    assert t_slip > fill  # the lock comes after the ramp, as J(s) above assumes
    r = _clutch_run(tmp_path, h=h, capacity=capacity, mu=mu, fill=fill)
    locks = _events(r, "lock", "C")
    assert len(locks) == 1
    assert locks[0] == pytest.approx(T1 + t_slip, abs=2 * h)
    # located by bisection: just past the crossing, within step/2^event_resolution (10)
    assert 0.0 <= locks[0] - (T1 + t_slip) <= h / 2**10
    a, b = r.speed("a"), r.speed("b")
    slip = (r.t >= T1) & (r.t < T1 + t_slip - 2 * h)
    s_ = r.t[slip] - T1
    impulse = np.where(s_ < fill, tc * s_**2 / (2 * fill or 1.0), tc * (s_ - fill / 2))
    np.testing.assert_allclose(a[slip], W0 - impulse / I1, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b[slip], impulse / I2, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(a[r.t < T1], W0)
    # locked: the common speed of momentum conservation, held
    locked = r.t > T1 + t_slip + 2 * h
    np.testing.assert_allclose(a[locked], W_COMMON, rtol=1e-9)
    np.testing.assert_allclose(b[locked], W_COMMON, rtol=1e-9)
    assert np.max(np.abs(a[locked] - b[locked])) < 1e-9 * W0
    assert all(lbl == "C" for lbl in np.array(r.engaged)[locked])
    loss = 0.5 * I1 * I2 / (I1 + I2) * W0**2
    assert _slip(r.energy) == pytest.approx(loss, rel=1e-6)
    assert r.energy["impacts"] < 1e-6 * loss  # the lock is smooth: no speed jump to book
    assert r.energy["stored_final"] == pytest.approx(0.5 * (I1 + I2) * W_COMMON**2, rel=1e-9)


def _check_driven_lock(r, h: float, drive: float, slips: bool, on: str) -> None:
    """The speeds after T_DRIVE of the locked clutch with the torque τ on body ``on``: both
    at W_COMMON + τ/(I₁+I₂)·t while it holds; once it slips, ``on`` at (τ − T_c)/I_on and
    the other at T_c/I_other, ``on`` ahead."""
    other = "b" if on == "a" else "a"
    i_on, i_other = {"a": I1, "b": I2}[on], {"a": I1, "b": I2}[other]
    breaks = _events(r, "slip", "C")
    w_on, w_other = r.speed(on), r.speed(other)
    late = r.t > T_DRIVE + 2 * h
    dt = r.t[late] - T_DRIVE
    # the step torque is sampled on the steps, so it acts up to one step early: ≤ τ·h/I
    tol = drive * h / i_on
    if not slips:
        assert breaks == []
        np.testing.assert_allclose(w_on[late], W_COMMON + drive / (I1 + I2) * dt, atol=tol)
        assert np.max(np.abs(w_on - w_other)[r.t > T1 + T_SLIP + 2 * h]) < 1e-9 * W0
    else:
        assert breaks == [pytest.approx(T_DRIVE, abs=h)]
        np.testing.assert_allclose(w_on[late], W_COMMON + (drive - TC) / i_on * dt, atol=tol)
        np.testing.assert_allclose(
            w_other[late], W_COMMON + TC / i_other * dt, atol=TC * h / i_other
        )
        assert np.all(w_on[late] > w_other[late])


@pytest.mark.parametrize(
    "drive, slips",
    [(0.8 * TC, False), (1.2 * TC, False), (3.0 * TC, True)],
    ids=["below-capacity", "above-capacity-but-carried-torque-below", "carried-torque-above"],
)
def test_locked_friction_clutch_under_a_drive_torque(tmp_path, drive, slips):
    """A torque τ on I₁ after the lock: the clutch carries τ·I₂/(I₁+I₂); it holds while that
    is within T_c, else it slips again with I₁ at (τ − T_c)/I₁ and I₂ at T_c/I₂."""
    h = 1e-4
    r = _clutch_run(tmp_path, drive, h)
    carried = drive * I2 / (I1 + I2)
    assert (carried > TC) == slips
    _check_driven_lock(r, h, drive, slips, on="a")


@pytest.mark.parametrize(
    "drive, slips", [(2.0 * TC, False), (4.0 * TC, True)], ids=["holds", "slips"]
)
def test_locked_friction_clutch_driven_on_its_other_side(tmp_path, drive, slips):
    """The torque τ on I₂ (the clutch's b side): the clutch carries τ·I₁/(I₁+I₂), 2.9 N·m
    of 5 at τ = 10 N·m, so it holds; at 20 N·m it carries 5.7 and slips, I₂ at
    (τ − T_c)/I₂ and I₁ at T_c/I₁. (The torque it carries was once weighed with the wrong
    side's inertia, τ·I₂/(I₁+I₂), so it slipped at 10 N·m.)"""
    h = 1e-4
    r = _clutch_run(tmp_path, drive, h, on="b")
    carried = drive * I1 / (I1 + I2)
    assert (carried > TC) == slips
    _check_driven_lock(r, h, drive, slips, on="b")


# --------------------------------------------------------------------------- 4. Coulomb friction


@pytest.mark.parametrize("tau", [1.5, -1.5, 3.0, -3.0, 2.5])
def test_coulomb_friction_under_a_constant_torque(tmp_path, tau):
    inertia, ts, duration = 0.02, 2.0, 0.2
    r = _run(
        tmp_path,
        examples.two_inertias(inertia, 0.05, clutch=False),
        {
            "duration": duration,
            "step": 1e-4,
            "sample_rate": 5000,  # a record every step: samples are integrator states
            "friction": [{"body": "a", "static": ts}],
            "torques": [{"type": "constant", "body": "a", "value": tau}],
        },
    )
    a, th = r.speed("a"), r.theta[:, _index(r)["a"]]
    if abs(tau) <= ts:
        assert np.all(a == 0.0) and np.all(th == 0.0)
        assert r.energy["source_work"] == 0.0
    else:
        alpha = (tau - math.copysign(ts, tau)) / inertia
        np.testing.assert_allclose(a, alpha * r.t, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(th, 0.5 * alpha * r.t**2, rtol=1e-9, atol=1e-12)
        angle = 0.5 * abs(alpha) * duration**2
        assert r.energy["source_work"] == pytest.approx(abs(tau) * angle, rel=1e-9)
        assert _slip(r.energy) == pytest.approx(ts * angle, rel=1e-9)
    np.testing.assert_allclose(r.speed("b"), 0.0)


def test_coulomb_friction_stops_around_each_torque_zero(tmp_path):
    """A sine torque of amplitude A ≥ T_s on a body with I/k_v = 1 ms: it stands for
    2·asin(T_s/A)/(2πf) around each zero of the torque (10 %)."""
    amplitude, f, ts = 1.0, 2.0, 0.25
    r = _run(
        tmp_path,
        examples.two_inertias(1e-5, 0.05, clutch=False),
        {
            "duration": 1.1,
            "step": 1e-4,
            "friction": [{"body": "a", "static": ts, "viscous": 0.01}],
            "torques": [{"type": "sine", "body": "a", "amplitude": amplitude, "frequency": f}],
        },
    )
    stop = 2 * math.asin(ts / amplitude) / (2 * math.pi * f)  # 0.0402 s
    locks = _events(r, "lock", "friction:a")
    slips = _events(r, "slip", "friction:a")
    zeros = [k / (2 * f) for k in range(1, 5)]  # 0.25, 0.5, 0.75, 1.0
    assert locks[0] == 0.0 and len(locks) == len(zeros) + 1 and len(slips) == len(zeros) + 1
    assert slips[0] == pytest.approx(stop / 2, rel=0.1)  # from rest at t = 0
    for zero, on, off in zip(zeros, locks[1:], slips[1:]):
        assert off - on == pytest.approx(stop, rel=0.1)
        assert (on + off) / 2 == pytest.approx(zero, abs=0.1 * stop)
    # the samples agree: the body stands still for the same total time
    dt = r.t[1] - r.t[0]
    standing = np.count_nonzero(r.speed("a") == 0.0) * dt
    assert standing == pytest.approx(stop / 2 + len(zeros) * stop, rel=0.1)


# --------------------------------------------------------------------------- 5. paper Section IV


def test_paper_section4_ratios_and_peaks():
    sc, t = load_scenario(ROOT / "configs" / "paper_section4.yaml")
    r = simulate(sc, t)
    first, second = r.phases
    assert first.ratio == pytest.approx(1 + 0.0597 / 0.0358, rel=1e-3)  # 2.668, set u2
    assert second.ratio == pytest.approx(1 + 0.0716 / 0.0239, rel=1e-3)  # 3.996, set u1
    assert first.peak_input_rpm == pytest.approx(267, rel=0.03)
    assert second.peak_input_rpm == pytest.approx(267, rel=0.03)
    assert first.peak_output_rpm == pytest.approx(100, rel=0.03)
    assert second.peak_output_rpm == pytest.approx(67, rel=0.03)
    assert abs(r.energy["balance_error"]) < 1e-3 * r.energy["source_work"]


# --------------------------------------------------------------------------- 6. topology change


def _continuity(r, t_event: float, speeds=None) -> None:
    """No jump across the sample pair that brackets t_event: the angle change is what the
    speeds give (trapezoid, whose error is ≤ dt²·max|ω̇|/4 for any motion with bounded
    ω̇; a speed jump inside the pair is allowed for by |Δθ| ≤ dt·max|ω|), and the speeds
    (of the bodies ``speeds``, all by default) change no more than their neighbours'."""
    dt = r.t[1] - r.t[0]
    k = int(np.searchsorted(r.t, t_event - 1e-9))  # first sample at or after the event
    dth = np.diff(r.theta, axis=0)
    trap = 0.5 * dt * (r.omega[1:] + r.omega[:-1])
    dw = np.abs(np.diff(r.omega, axis=0))
    bound = 0.5 * dt * dw.max(axis=0) + 1e-12  # 2 × dt²·max|ω̇|/4
    for j in (k - 1, k):
        reach = dt * np.maximum(abs(r.omega[j]), abs(r.omega[j + 1])) + bound
        assert np.all(np.abs(dth[j]) <= reach), (r.t[j], dth[j], reach)
    sel = list(range(len(r.bodies))) if speeds is None else list(speeds)
    for j in (k - 1, k):
        err = np.abs(dth[j] - trap[j])[sel]
        assert np.all(err <= bound[sel]), (r.t[j], err, bound[sel])
    near = np.r_[dw[k - 6 : k - 1], dw[k + 1 : k + 6]].max(axis=0)[sel]
    jump = dw[k - 1 : k + 1].max(axis=0)[sel]
    assert np.all(jump <= 2 * near + 1e-9), (jump, near)


@pytest.mark.parametrize("backlash", [0.0, 2e-4], ids=["no-backlash", "backlash"])
def test_brake_hold_and_release_keep_every_body_moving(tmp_path, backlash):
    """The ring, spun backwards by the reaction, is braked at t0 (it stops where it is, the
    rest keep their speeds) and released at t1 from rest: no body's angle jumps at either
    change, and at the release no speed jumps either."""
    t0, t1 = 0.05, 0.1
    r = _run(
        tmp_path,
        _planetary(k=1e5, c=5.0, ks=200.0, cs=0.05, backlash=backlash),
        {
            "duration": 0.2,
            "step": 1e-4,
            "sample_rate": 2000,
            "torques": [{"type": "constant", "body": "in", "value": 2.0}],
            "schedule": [{"time": t0, "engage": ["B_r"]}, {"time": t1, "release": ["B_r"]}],
        },
    )
    ix = _index(r)
    ring = ix["r"]
    k0 = int(np.searchsorted(r.t, t0 - 1e-9))
    th_ring = r.theta[k0, ring]
    assert r.omega[k0 - 1, ring] < -1.0 and abs(th_ring) > 1e-3  # it was moving
    held = (r.t >= t0 - 1e-9) & (r.t <= t1 + 1e-9)
    assert np.all(r.theta[held, ring] == th_ring) and np.all(r.omega[held, ring] == 0.0)
    assert np.any(r.omega[r.t > t1, ring] != 0.0)  # released, it takes up the reaction again
    w_ring = 2 * r.omega[k0 - 1, ring] - r.omega[k0 - 2, ring]  # extrapolated to t0
    loss = 0.5 * INERTIA["r"] * w_ring**2  # a brake stops its body, the others keep going
    assert r.energy["impacts"] == pytest.approx(loss, rel=1e-2)
    on = (r.t >= t0 - 1e-9) & (r.t < t1 - 1e-9)  # a sample at an event shows the new state
    assert {lbl for lbl, h in zip(r.engaged, on) if h} == {"B_r"}
    assert r.engaged[k0 - 1] == "-" and r.engaged[-1] == "-"
    others = [ix[b] for b in r.bodies if b != "r"]
    _continuity(r, t0, speeds=others)
    _continuity(r, t1)


def test_ideal_clutch_engage_and_release_against_oscillators(tmp_path):
    """a and b each on a torsion spring to ground; an ideal clutch joins them at t1 and
    lets go at t2. Closed form: free oscillators, one merged oscillator about the
    equilibrium of the offset springs, free oscillators again from the state at t2."""
    ia, ib, ka, kb = 0.02, 0.05, 50.0, 20.0
    wa0, wb0, t1, t2, h = 3.0, -2.0, 0.05, 0.12, 1e-4
    shafts = [
        {"id": "ka", "between": ["a", "ground"], "stiffness": ka},
        {"id": "kb", "between": ["b", "ground"], "stiffness": kb},
    ]
    r = _run(
        tmp_path,
        examples.two_inertias(ia, ib, shafts=shafts),
        {
            "duration": 0.25,
            "step": h,
            "sample_rate": 1 / (2 * h),
            "initial_speeds": {"a": wa0, "b": wb0},
            "schedule": [{"time": t1, "engage": ["C"]}, {"time": t2, "release": ["C"]}],
        },
    )

    def free(theta0, w0, wn, s):
        """Angle and speed of θ'' = −wn²·θ from (theta0, w0) after time s."""
        c, sn = np.cos(wn * s), np.sin(wn * s)
        return theta0 * c + w0 / wn * sn, -theta0 * wn * sn + w0 * c

    na, nb = math.sqrt(ka / ia), math.sqrt(kb / ib)
    th_a1, w_a1 = free(0.0, wa0, na, t1)
    th_b1, w_b1 = free(0.0, wb0, nb, t1)
    wc = (ia * w_a1 + ib * w_b1) / (ia + ib)
    nm = math.sqrt((ka + kb) / (ia + ib))
    u_eq = -(ka * th_a1 + kb * th_b1) / (ka + kb)  # both move by u: Σk(θ₁ + u) = 0

    def merged(s):
        u, du = free(-u_eq, wc, nm, s)
        return u + u_eq, du

    u2, du2 = merged(t2 - t1)
    t = r.t
    pre, mid, post = t < t1 - 1e-9, (t >= t1 - 1e-9) & (t < t2 - 1e-9), t >= t2 - 1e-9
    exp = {}
    for name, th1, n0, w0, n_free in (("a", th_a1, na, wa0, na), ("b", th_b1, nb, wb0, nb)):
        theta, omega = np.empty_like(t), np.empty_like(t)
        theta[pre], omega[pre] = free(0.0, w0, n0, t[pre])
        u, du = merged(t[mid] - t1)
        theta[mid], omega[mid] = th1 + u, du
        theta[post], omega[post] = free(th1 + u2, du2, n_free, t[post] - t2)
        exp[name] = theta, omega
    ix = _index(r)
    for name in ("a", "b"):
        theta, omega = exp[name]
        np.testing.assert_allclose(r.theta[:, ix[name]], theta, atol=1e-7)
        np.testing.assert_allclose(r.omega[:, ix[name]], omega, atol=1e-6)
    loss = 0.5 * ia * ib / (ia + ib) * (w_a1 - w_b1) ** 2
    assert r.energy["impacts"] == pytest.approx(loss, rel=1e-9)
    _continuity(r, t2)  # the release: angles and speeds both continuous


# --------------------------------------------------------------------------- 7. validation


def _rejected(tmp_path, lines: list[str]) -> ConfigError:
    """The error of a scenario written line by line, on the two-body train."""
    (tmp_path / "train.yaml").write_text(yaml.safe_dump(examples.two_inertias(), sort_keys=False))
    path = tmp_path / "scenario.yaml"
    path.write_text("\n".join([*lines, ""]))
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    return info.value


def test_unknown_element_in_the_schedule_names_its_line(tmp_path):
    error = _rejected(
        tmp_path,
        [
            "title: bad schedule",
            "transmission: train.yaml",
            "duration: 1.0",
            "schedule:",
            "  - time: 0.1",
            "    engage: [C]",
            "  - time: 0.5",
            "    release: [C_typo]",
        ],
    )
    issues = error.issues
    assert len(issues) == 1
    issue = issues[0]
    assert "unknown clutch or brake 'C_typo'" in issue.message
    assert issue.line == 8  # the line of `release: [C_typo]`
    assert issue.path == ("schedule", 1, "release", 0)
    assert issue.column == 15  # at `C_typo` inside the flow list
    assert issue.hint == "elements: C"  # no close match: the known elements are listed
    assert "scenario.yaml:8:15: schedule[1].release[0]" in str(error)


def test_misspelt_scenario_fields_are_hinted_from_their_own_model(tmp_path):
    """An unknown key in a torque, a load, an element model or at the top is named at its
    line, with the fields of that very model (a sine torque's, a vehicle load's), not the
    transmission's; the union tag (`type: sine`) is not mistaken for a key."""
    error = _rejected(
        tmp_path,
        [
            "title: typos",
            "transmission: train.yaml",
            "duration: 1.0",
            "torques:",
            "  - {type: sine, body: a, amplitud: 1.0, frequency: 0.4}",
            "loads:",
            "  - {type: vehicle, body: b, inertia: 1.0, areo: 0.1}",
            "elements:",
            "  C: {model: friction, capacity: 10, muu: 0.1}",
            "schedul: []",
        ],
    )
    found = {i.path: (i.line, i.hint) for i in error.issues}
    assert found[("torques", 0, "amplitud")] == (
        5, "did you mean 'amplitude'? allowed fields: type, body, amplitude, frequency, phase, offset"
    )  # fmt: skip
    line, hint = found[("loads", 0, "areo")]
    assert line == 7 and hint.startswith("did you mean 'aero'? allowed fields: type, body, inertia")
    line, hint = found[("elements", "C", "muu")]
    assert line == 9 and hint.startswith("did you mean 'mu'? allowed fields: model, capacity, mu")
    line, hint = found[("schedul",)]
    assert line == 10 and hint.startswith("did you mean 'schedule'? allowed fields: title, notes")
    assert len(found) == 4


def test_a_top_level_key_named_like_a_value_is_just_unknown(tmp_path):
    """`type: duration` at the top, with no duration: a missing field and an unknown one,
    not a crash (a union tag is looked for only where one can be)."""
    error = _rejected(tmp_path, ["title: t", "transmission: train.yaml", "type: duration"])
    found = {i.path: (i.message, i.hint) for i in error.issues}
    assert found[("duration",)] == (
        "Field required",
        "add `duration:` here (see docs/simulation.md)",
    )
    assert found[("type",)][0] == "unknown field 'type'"


def test_a_torque_entry_that_fails_its_own_check_is_named_as_the_entry(tmp_path):
    """A ramp ending before it starts: pydantic puts the member's tag (`ramp`) last in the
    location; the error names the entry, `torques[0]`, not a key `ramp` nobody wrote."""
    error = _rejected(
        tmp_path,
        [
            "title: t",
            "transmission: train.yaml",
            "duration: 1.0",
            "torques:",
            "  - {type: ramp, body: a, start: 1.0, end: 0.5, initial: 0, final: 1}",
        ],
    )
    (issue,) = error.issues
    assert issue.path == ("torques", 0) and issue.line == 5
    assert "must come after" in issue.message


def test_a_transmission_given_as_the_scenario_says_so(tmp_path):
    path = tmp_path / "train.yaml"
    path.write_text(yaml.safe_dump(examples.two_inertias(), sort_keys=False))
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    (issue,) = info.value.issues
    assert issue.message == "this is a transmission, not a scenario"
    assert "transmission: file.yaml" in issue.hint


@pytest.mark.parametrize("model", ["ideal", "friction"])
def test_schedule_entry_at_time_zero_is_applied_or_rejected(tmp_path, model):
    """The schema accepts `time: 0`; such an entry must either act at t = 0 or be an error,
    never be dropped without a word."""
    i1, i2, w1 = 0.02, 0.05, 10.0
    scenario = {
        "duration": 0.1,
        "step": 1e-4,
        "initial_speeds": {"a": w1, "b": 0.0},
        "elements": {"C": {"model": model, "capacity": 1.0}} if model == "friction" else {},
        "schedule": [{"time": 0.0, "engage": ["C"]}],
    }
    try:
        r = _run(tmp_path, examples.two_inertias(i1, i2), scenario)
    except ConfigError as exc:
        assert any(i.path[:1] == ("schedule",) for i in exc.issues)
        return
    assert _events(r, "engage") == [0.0]
    assert r.speed("b")[-1] > 0.0  # the clutch acted on b


@pytest.mark.parametrize("model", ["ideal", "friction"])
@pytest.mark.parametrize("element", ["B_r", "C_rc"])
def test_input_speed_alone_fills_the_drive_state(tmp_path, element, model):
    """`initial_speeds` with the input alone, in a drive state of initial_engaged: every body
    starts at its rigid speed. Ring held (B_r): ω_c = ω_s·r_s/(r_s + r_r); ring to carrier
    (C_rc): the set turns as one. Planet from the sun mesh: r_s(ω_s − ω_c) + r_p(ω_p − ω_c) = 0."""
    w_in = 20.0
    scenario = {
        "duration": 0.01,
        "step": 1e-4,
        "initial_engaged": [element],
        "initial_speeds": {"in": w_in},
    }
    if model == "friction":
        scenario["elements"] = {element: {"model": "friction", "capacity": 50.0}}
    r = _run(tmp_path, _planetary(k=1e5, c=5.0, ks=200.0, cs=0.05), scenario)
    wc = w_in * RS / (RS + RR) if element == "B_r" else w_in
    wr = 0.0 if element == "B_r" else w_in
    wp = wc - RS / RP * (w_in - wc)
    expected = {"in": w_in, "s": w_in, "p": wp, "c": wc, "r": wr, "out": wc}
    got = dict(zip(r.bodies, r.omega[0]))
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-12)


# --------------------------------------------------------------------------- 8. models and runs


def _same(r1, r2) -> None:
    """Two results identical to the bit."""
    assert np.array_equal(r1.t, r2.t)
    assert np.array_equal(r1.theta, r2.theta) and np.array_equal(r1.omega, r2.omega)
    assert r1.engaged == r2.engaged and r1.events == r2.events
    assert r1.energy == r2.energy and r1.phases == r2.phases


def test_one_model_simulated_twice_gives_identical_results(tmp_path):
    """The model is not changed by a run (the friction clutch's apply and release times are
    the run's): the lossy run, with its clutch filling, slipping, locking and releasing,
    twice from one model, and once more from a model built afresh."""
    r = _lossy_run(tmp_path, 1e-4, 1e-4)
    sc, t = load_scenario(tmp_path / "scenario.yaml")
    model = build_model(sc, t)
    first, second = simulate_model(model), simulate_model(model)
    assert _events(first, "release", "C_rc") and _events(first, "lock", "C_rc")
    _same(first, second)
    _same(first, r)


def test_a_result_does_not_change_when_another_run_is_computed(tmp_path):
    """A result is read-only, and another run (on another model) leaves it as it was."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    r = _clutch_run(tmp_path / "a")
    kept = (r.t.copy(), r.theta.copy(), r.omega.copy(), dict(r.energy), list(r.events))
    _clutch_run(tmp_path / "b", drive=3.0 * TC)
    assert np.array_equal(r.t, kept[0]) and np.array_equal(r.theta, kept[1])
    assert np.array_equal(r.omega, kept[2])
    assert r.energy == kept[3] and list(r.events) == kept[4]
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.t = r.t + 1.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        r.omega[0, 0] = 1.0


def test_a_window_from_a_snapshot_continues_the_run(tmp_path):
    """The friction clutch run of section 3 with a fill ramp of 0.1 s, stopped at 0.15 s
    (an empty schedule entry there), halfway up the ramp while it slips: the state there,
    run on to the end, gives the run's own samples (at the same absolute times), the same
    lock and the same slip loss; the ramp is carried over with the state (at full capacity
    from 0.15 s the clutch would lock 24 ms sooner)."""
    t_stop, h, fill = 0.15, 1e-4, 0.1
    sc = {
        "duration": 0.7,
        "step": h,
        "initial_speeds": {"a": W0, "b": 0.0},
        "elements": {"C": {"model": "friction", "capacity": TC, "fill_time": fill}},
        "schedule": [{"time": T1, "engage": ["C"]}, {"time": t_stop}],
    }
    full = _run(tmp_path, examples.two_inertias(I1, I2), sc)
    start = full.snapshot(t_stop)
    assert start.t == pytest.approx(t_stop, abs=1e-12) and start.engaged == {"C"}
    assert start.ramps["C"].t_on == pytest.approx(T1)
    scenario, train = load_scenario(tmp_path / "scenario.yaml")
    part = simulate(scenario, train, t_span=(t_stop, 0.7), initial=start)
    late = full.t >= t_stop - 1e-12
    assert np.array_equal(part.t, full.t[late])
    np.testing.assert_allclose(part.omega, full.omega[late], rtol=0, atol=1e-9 * W0)
    np.testing.assert_allclose(part.theta, full.theta[late], rtol=0, atol=1e-9 * W0)
    locks = _events(full, "lock", "C")
    assert len(locks) == 1 and _events(part, "lock", "C") == [pytest.approx(locks[0], abs=h / 2**9)]
    assert locks[0] == pytest.approx(T1 + fill / 2 + T_SLIP, abs=2 * h)  # J(s) of section 3
    slip_after = full.energy["clutch_slip"] - _clutch_energy_before(full, t_stop)
    assert part.energy["clutch_slip"] == pytest.approx(slip_after, rel=1e-6)
    assert part.energy["stored_initial"] == pytest.approx(
        0.5 * (I1 * start.omega[0] ** 2 + I2 * start.omega[1] ** 2), rel=1e-12
    )


def _clutch_energy_before(r, t: float) -> float:
    """The clutch slip loss of the two-inertia run up to t, from its samples: the kinetic
    energy lost (no spring stores any, no torque acts)."""
    k = int(np.argmin(np.abs(r.t - t)))
    return 0.5 * I1 * W0**2 - 0.5 * (I1 * r.omega[k, 0] ** 2 + I2 * r.omega[k, 1] ** 2)


def test_a_window_without_a_snapshot_starts_from_the_scenario_state(tmp_path):
    """``t_span`` alone: the scenario's start state at t0, its schedule and torques at
    absolute time. A free body under a step torque (1 N·m from 0.05 s) from 0.02 to 0.1 s:
    at rest until 0.05 s, then ω = τ·(t − 0.05)/I."""
    r = _run(
        tmp_path,
        examples.two_inertias(I1, I2, clutch=False),
        {"duration": 0.2, "step": 1e-4,
         "torques": [{"type": "step", "body": "a", "time": 0.05, "after": 1.0}]},
    )  # fmt: skip
    sc, t = load_scenario(tmp_path / "scenario.yaml")
    part = simulate(sc, t, t_span=(0.02, 0.1))
    assert part.t[0] == pytest.approx(0.02) and part.t[-1] == pytest.approx(0.1)
    np.testing.assert_allclose(part.t, r.t[(r.t >= 0.02 - 1e-12) & (r.t <= 0.1 + 1e-12)])
    expected = np.maximum(part.t - 0.05, 0.0) / I1
    np.testing.assert_allclose(part.speed("a"), expected, rtol=0, atol=1e-4 / I1)
    assert part.energy["source_work"] == pytest.approx(0.5 * I1 * expected[-1] ** 2, rel=1e-9)


@pytest.mark.parametrize("span", [(0.1, 0.05), (-0.1, 0.1), (0.0, 0.8)])
def test_a_window_outside_the_scenario_is_refused(tmp_path, span):
    r = _clutch_run(tmp_path)
    sc, t = load_scenario(tmp_path / "scenario.yaml")
    with pytest.raises(ValueError, match="t_span"):
        simulate(sc, t, t_span=span)
    with pytest.raises(ValueError, match="initial state"):
        simulate(sc, t, t_span=(0.2, 0.3), initial=r.snapshot(0.1))

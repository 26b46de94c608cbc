"""`plantrain modal` on valid transmissions that used to exit 1 (issue rule 4).

The undamped problem K·φ = ω²·M·φ (M diagonal, positive) is solved as an SVD of the spring
factor scaled by M^-½ (relative accuracy for any inertia spread); the damped one as a standard
eigenproblem in modal coordinates. Every expected value comes from outside plantrain: closed
forms for one- and two-degree-of-freedom chains (ζ = c/(2√(k·I)), proportional damping
ζ = β·ω/2), and scipy.linalg.eigh or 140-digit mpmath on matrices written out here by hand.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

import plantrain as pt
import plantrain.analysis.damped as damped
import plantrain.analysis.linalg as la
import plantrain.analysis.modal as pm
from plantrain import examples, structure
from plantrain.analysis.linalg import generalized_modes, psd_factor
from plantrain.config import presets
from plantrain.output.cli import main

# minimal.yaml's set: radii and meshes; three lumped planets
RS, RP, RR, N = 0.02, 0.015, 0.05, 3
KSP, KRP, CMESH = 2.56e8, 3.87e8, 820.0


def write(tmp_path, text, name="t.yaml"):
    """The YAML text, or a builder's data, as a file of the test's folder."""
    path = tmp_path / name
    path.write_text(text if isinstance(text, str) else yaml.safe_dump(text, sort_keys=False))
    return str(path)


def run_modal(capsys, path, *engage, extra=()):
    """Exit code, parsed JSON and stderr of `plantrain modal PATH --engage ... --json`."""
    args = ["modal", path]
    for e in engage:
        args += ["--engage", e]
    code = main([*args, "--json", *extra])
    out = capsys.readouterr()
    return code, (json.loads(out.out) if code == 0 else None), out.err


def planetary_set(sid, s, p, c, r, radii=(RS, RP, RR), damping=CMESH):
    rs, rp, rr = radii
    return f"""
  - id: {sid}
    carrier: {c}
    members: {{sun: {s}, planet: {p}, ring: {r}}}
    planets: {N}
    radii: {{sun: {rs!r}, planet: {rp!r}, ring: {rr!r}}}
    meshes:
      sun_planet: {{stiffness: {KSP!r}, damping: {damping!r}}}
      ring_planet: {{stiffness: {KRP!r}, damping: {damping!r}}}"""


def minimal_yaml(Is=1.0e-4, Ip=2.0e-5, Ic=3.0e-3, Ir=1.2e-2):
    """tests/data/good/minimal.yaml with its inertias as given."""
    return f"""title: minimal set, inertias set by the test
input: sun1
output: carrier1
bodies:
  - {{id: sun1, kind: sun, inertia: {Is!r}}}
  - {{id: planet1, kind: planet, inertia: {Ip!r}}}
  - {{id: carrier1, kind: carrier, inertia: {Ic!r}}}
  - {{id: ring1, kind: ring, inertia: {Ir!r}}}
planetary_sets:{planetary_set("set1", "sun1", "planet1", "carrier1", "ring1")}
brakes:
  - {{id: B_ring, body: ring1}}
"""


def ring_held_KM(Is, Ip, Ic):
    """K and M over (θ_s, θ_p, θ_c) of the minimal set with its ring held, by hand:
    δ_s = r_s θ_s + r_p θ_p − (r_s + r_p) θ_c,  δ_r = −r_p θ_p + (r_p − r_r) θ_c."""
    ds = np.array([RS, RP, -(RS + RP)])
    dr = np.array([0.0, -RP, RP - RR])
    K = N * KSP * np.outer(ds, ds) + N * KRP * np.outer(dr, dr)
    return K, np.diag([Is, N * Ip, Ic])


def chain_data(m1, m2, k1, k2, c1=0.0, c2=0.0):
    """Ground –k1– A –k2– B: the ground is body G, held by brake BG; A is the input."""
    data = examples.chain([m1, m2], [k1, k2], [c1, c2], title="two-inertia chain")
    return data | {"input": "A"}


def chain_omega(m1, m2, k1, k2):
    """ω² of the grounded chain, roots of ω⁴ − bω² + c, taken without cancellation."""
    b = (k1 + k2) / m1 + k2 / m2
    c = k1 * k2 / (m1 * m2)
    hi = (b + math.sqrt(b * b - 4 * c)) / 2
    return np.sqrt([c / hi, hi])


# ------------------------------------------------- 1. the failing cases now exit 0


@pytest.mark.parametrize(
    "inertias",
    [dict(Ip=1.0e-30), dict(Ic=1.0e30), dict(Ip=1.0e-30, Ic=1.0e30), dict(Is=1e30, Ip=1e-30)],
    ids=["planet-1e-30", "carrier-1e30", "both", "sun-1e30-planet-1e-30"],
)
def test_extreme_inertia_in_a_set_exits_0_with_eigh_frequencies(tmp_path, capsys, inertias):
    """These raised 'could not pair the roots with the modes' (exit 1)."""
    given = dict(Is=1.0e-4, Ip=2.0e-5, Ic=3.0e-3) | inertias
    code, d, err = run_modal(capsys, write(tmp_path, minimal_yaml(**given)), "B_ring")
    assert code == 0, err
    K, M = ring_held_KM(**given)
    assert d["rigid_body_modes"] == 1  # the drive: sun and carrier turn together
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)[1:]
    np.testing.assert_allclose(d["frequencies_rad_s"], np.sqrt(w2), rtol=1e-9)
    # the roots pair now: every mode has its damping ratio (damped meshes: ζ > 0), no warning
    assert d["warnings"] == [] and "warning" not in err
    assert len(d["damping_ratios"]) == 2
    assert all(z is not None and math.isfinite(z) and z > 0 for z in d["damping_ratios"])


def two_locked_sets_yaml():
    """Two sets locked by links (common sun, carrier 1 = ring 2, ring 1 = carrier 2) with a
    brake on the sun: eight bodies merge into four coordinates."""
    bodies = [
        ("s1", "sun", 1.0e-4), ("p1", "planet", 2.0e-5), ("c1", "carrier", 3.0e-3),
        ("r1", "ring", 1.2e-2), ("s2", "sun", 2.0e-4), ("p2", "planet", 1.5e-5),
        ("c2", "carrier", 4.0e-3), ("r2", "ring", 1.0e-2),
    ]  # fmt: skip
    lines = "\n".join(f"  - {{id: {b}, kind: {k}, inertia: {i!r}}}" for b, k, i in bodies)
    return f"""title: two sets locked by links, brake on the sun
input: r1
output: c1
bodies:
{lines}
planetary_sets:{planetary_set("set1", "s1", "p1", "c1", "r1")}{
        planetary_set("set2", "s2", "p2", "c2", "r2", radii=(0.03, 0.01, 0.05))
    }
links:
  - {{id: L_sun, between: [s1, s2]}}
  - {{id: L_c1r2, between: [c1, r2]}}
  - {{id: L_r1c2, between: [r1, c2]}}
brakes:
  - {{id: B_sun, body: s1}}
"""


def test_two_sets_locked_by_links_with_a_sun_brake(tmp_path, capsys):
    """By hand over (θ_p1, θ_c1 = θ_r2, θ_r1 = θ_c2, θ_p2), suns held."""
    code, d, err = run_modal(capsys, write(tmp_path, two_locked_sets_yaml()), "B_sun")
    assert code == 0, err
    p1, cr, rc, p2 = range(4)
    rows, ks = [], []
    for (rs, rp, rr), p, c, r in (((RS, RP, RR), p1, cr, rc), ((0.03, 0.01, 0.05), p2, rc, cr)):
        ds, dr = np.zeros(4), np.zeros(4)
        ds[p] += rp
        ds[c] -= rs + rp
        dr[r] += rr
        dr[p] -= rp
        dr[c] += rp - rr
        rows += [ds, dr]
        ks += [N * KSP, N * KRP]
    K = sum(k * np.outer(r, r) for k, r in zip(ks, rows))
    M = np.diag([N * 2.0e-5, 3.0e-3 + 1.0e-2, 1.2e-2 + 4.0e-3, N * 1.5e-5])
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    dof = d["rigid_body_modes"]
    assert dof == 4 - np.linalg.matrix_rank(np.array(rows))
    np.testing.assert_allclose(d["frequencies_rad_s"], np.sqrt(w2[dof:]), rtol=1e-9)
    assert len(d["damping_ratios"]) == len(d["frequencies_rad_s"])  # one per mode, not none
    assert all(z is not None and 0 < z < 1 for z in d["damping_ratios"])


def test_the_damped_solve_never_calls_the_generalized_eigensolver(monkeypatch):
    """ggev ('did not converge') is out of the path: eig with a B matrix raises here."""
    real_eig = scipy.linalg.eig
    calls = []

    def eig(a, b=None, *args, **kw):
        calls.append(b is None)
        if b is not None:
            raise np.linalg.LinAlgError("ggev did not converge")
        return real_eig(a, *args, **kw)

    monkeypatch.setattr(scipy.linalg, "eig", eig)
    t = pt.loads(two_locked_sets_yaml()).transmission
    g = structure.build_graph(t)
    full = structure.assemble(g)
    m = pm.modes(full, structure.reduce(full, structure.merge(g, ["B_sun"])))
    assert calls and all(calls)  # the damped solve went through eig, never with a B matrix
    assert m.warnings == ()
    assert np.all(np.isfinite(m.damping_ratios))


# --------------------------------------------- 2. accuracy at 1e-30 and 1e30, closed forms


@pytest.mark.parametrize(
    "m1, m2", [(1e-30, 1e-2), (1e-2, 1e30), (1e-30, 1e30), (1e30, 1e-30)], ids=str
)
def test_two_dof_chain_closed_form_at_extreme_inertias(tmp_path, capsys, m1, m2):
    """ω spans up to 30 decades; each frequency to 1e-13 relative."""
    k1, k2 = 3.0e5, 5.0e4
    code, d, err = run_modal(capsys, write(tmp_path, chain_data(m1, m2, k1, k2)), "BG")
    assert code == 0, err
    assert d["rigid_body_modes"] == 0
    np.testing.assert_allclose(d["frequencies_rad_s"], chain_omega(m1, m2, k1, k2), rtol=1e-13)
    # mass-normalised shapes, unit energy shares
    phi = np.array(d["shapes"]).T
    np.testing.assert_allclose(phi.T @ np.diag([m1, m2]) @ phi, np.eye(2), atol=1e-13)
    for shares in (d["strain_energy_shares"], d["kinetic_energy_shares"]):
        np.testing.assert_allclose(np.sum(list(shares.values()), axis=0), 1.0, rtol=1e-13)


def test_free_three_body_chain_with_a_rigid_mode_at_extreme_inertias():
    """A (1e-30) –k1– B (1) –k2– C (1e30), free: ω = 0 and the roots of
    ω⁴ − [k1(1/m1 + 1/m2) + k2(1/m2 + 1/m3)]ω² + k1k2(m1 + m2 + m3)/(m1m2m3)."""
    m1, m2, m3, k1, k2 = 1e-30, 1.0, 1e30, 2.0e6, 7.0e5
    t = examples.drivetrain(
        examples.chain, [m1, m2, m3], [k1, k2], grounded=False, title="free chain"
    ).transmission
    g = structure.build_graph(t)
    full = structure.assemble(g)
    m = pm.modes(full, structure.reduce(full, structure.merge(g, [])))
    b = k1 * (1 / m1 + 1 / m2) + k2 * (1 / m2 + 1 / m3)
    c = k1 * k2 * (m1 + m2 + m3) / (m1 * m2 * m3)
    hi = (b + math.sqrt(b * b - 4 * c)) / 2
    assert m.rigid_body_modes == 1
    np.testing.assert_allclose(m.omega, np.sqrt([c / hi, hi]), rtol=1e-13)
    np.testing.assert_allclose(m.damping_ratios, 0.0, atol=0)  # no damper: exactly 0


@pytest.mark.parametrize("inertia", [2.0e-3, 1.0e-30, 1.0e30])
def test_one_dof_damping_ratio_closed_form(tmp_path, capsys, inertia):
    """One inertia on a damped shaft to ground: ζ = c/(2√(kI)), ω_d = ω√(1 − ζ²)."""
    k, zeta, I_ = 4.0e5, 0.03, inertia
    c = 2 * zeta * math.sqrt(k * I_)
    text = f"""title: one inertia on a shaft
input: G
output: A
bodies:
  - {{id: G, kind: other, inertia: 1.0}}
  - {{id: A, kind: other, inertia: {I_!r}}}
shafts:
  - {{id: k, between: [G, A], stiffness: {k!r}, damping: {c!r}}}
brakes:
  - {{id: BG, body: G}}
"""
    code, d, err = run_modal(capsys, write(tmp_path, text), "BG")
    assert code == 0, err
    w = math.sqrt(k / I_)
    np.testing.assert_allclose(d["frequencies_rad_s"], [w], rtol=1e-14)
    np.testing.assert_allclose(d["damping_ratios"], [c / (2 * math.sqrt(k * I_))], rtol=1e-12)
    np.testing.assert_allclose(
        d["damped_frequencies_hz"], [w * math.sqrt(1 - zeta**2) / (2 * math.pi)], rtol=1e-12
    )


@pytest.mark.parametrize("m1, m2", [(2e-3, 5e-2), (1e-30, 1e-2), (1e-2, 1e30)], ids=str)
def test_two_dof_stiffness_proportional_damping(tmp_path, capsys, m1, m2):
    """c_i = β·k_i makes C = βK: ζ_i = β·ω_i/2 exactly. With the softer mode at ζ = 0.01 the
    stiffer one is overdamped up to ζ ≈ 1e12 (its roots 14 decades apart); each ζ to 1e-9.
    (ζ = −Re λ/|λ| carries an absolute error of order 1e-16, so a ζ far below that is not
    resolved: the reason the softer mode, not the stiffer, sets β here.)"""
    k1, k2 = 3.0e5, 5.0e4
    w = chain_omega(m1, m2, k1, k2)
    beta = 2 * 0.01 / w[0]
    path = write(tmp_path, chain_data(m1, m2, k1, k2, c1=beta * k1, c2=beta * k2))
    code, d, err = run_modal(capsys, path, "BG")
    assert code == 0, err
    zeta = beta * w / 2
    np.testing.assert_allclose(d["damping_ratios"], zeta, rtol=1e-9)
    hz = np.where(zeta < 1, w * np.sqrt(np.abs(1 - zeta**2)), 0.0) / (2 * np.pi)
    np.testing.assert_allclose(d["damped_frequencies_hz"], hz, rtol=1e-9)


def test_minimal_set_accuracy_at_1e_30_and_1e30_against_mpmath():
    """The minimal set with its planets at 1e-30 and its carrier at 1e30: frequencies against
    140-digit eigenvalues of M^-½·K·M^-½ formed from the same double-precision K and M."""
    import mpmath as mp

    given = dict(Is=9.614e-5, Ip=1.0e-30, Ic=1.0e30)
    t = pt.loads(minimal_yaml(**given)).transmission
    g = structure.build_graph(t)
    full = structure.assemble(g)
    m = pm.modes(full, structure.reduce(full, structure.merge(g, ["B_ring"])))
    K, M = ring_held_KM(**given)
    with mp.workdps(140):
        s = [1 / mp.sqrt(mp.mpf(x)) for x in np.diag(M)]
        A = mp.matrix([[s[i] * mp.mpf(K[i, j]) * s[j] for j in range(3)] for i in range(3)])
        ref = sorted(float(mp.sqrt(abs(e))) for e in mp.eigsy(A, eigvals_only=True))[1:]
    np.testing.assert_allclose(m.omega, ref, rtol=1e-14)


# ------------------------------------------------------------------ 3. property, any scales


def random_problem(rng):
    n = int(rng.integers(2, 8))
    r = int(rng.integers(0, n + 1))
    light_or_heavy = rng.random(n) < 0.5
    mass = np.where(light_or_heavy, 10 ** rng.uniform(-30, 30, n), 10 ** rng.uniform(-4, -1, n))
    B = rng.standard_normal((r, n)) * 10 ** rng.uniform(3, 8)
    return B.T @ B, mass, n - r


def test_random_inertias_1e_30_to_1e30_give_the_rigid_count_and_finite_frequencies():
    rng = np.random.default_rng(20261216)
    for _ in range(120):
        K, mass, rigid = random_problem(rng)
        res = generalized_modes(K, mass)
        assert res.rigid == rigid
        assert np.all(res.omega[:rigid] == 0)
        assert np.all(np.isfinite(res.omega)) and np.all(res.omega[rigid:] > 0)
        assert np.all(np.diff(res.omega) >= 0)
        assert np.all(np.isfinite(res.shapes))
        # mass-normalised: (√m·φ) orthonormal
        y = np.sqrt(mass)[:, None] * res.shapes
        np.testing.assert_allclose(y.T @ y, np.eye(len(mass)), atol=1e-12)


def test_random_inertias_frequencies_against_mpmath():
    """Relative accuracy for every elastic frequency, whatever the inertia spread (60 cases)."""
    import mpmath as mp

    rng = np.random.default_rng(7)
    worst, checked = 0.0, 0
    for _ in range(60):
        K, mass, rigid = random_problem(rng)
        n = len(mass)
        res = generalized_modes(K, mass)
        with mp.workdps(140):
            s = [1 / mp.sqrt(mp.mpf(x)) for x in mass]
            A = mp.matrix([[s[i] * mp.mpf(K[i, j]) * s[j] for j in range(n)] for i in range(n)])
            ref = sorted(float(mp.sqrt(abs(e))) for e in mp.eigsy(A, eigvals_only=True))
        ref = np.array(ref[rigid:])
        assert len(res.omega) - rigid == ref.size
        if ref.size:
            worst = max(worst, float(np.max(np.abs(res.omega[rigid:] - ref) / ref)))
            checked += 1
    assert checked >= 40  # most random problems have elastic modes to compare
    assert worst < 1e-9


def test_psd_factor_rank_ignores_diagonal_scaling():
    """D·K·D has K's rank for any diagonal D: the test runs on the equilibrated matrix."""
    rng = np.random.default_rng(3)
    B = rng.standard_normal((3, 6))
    K = B.T @ B
    D = np.diag(10 ** rng.uniform(-30, 30, 6))
    for KK in (K, D @ K @ D, 1e20 * K):
        F = psd_factor(KK)
        assert F.shape == (3, 6)
        np.testing.assert_allclose(F.T @ F, KK, rtol=0, atol=1e-12 * np.abs(KK).max())


# ------------------------------------------------------------- 4. fallbacks and warnings


def test_unpaired_roots_give_null_ratios_and_a_warning(tmp_path, capsys, monkeypatch):
    """If no pair is found, frequencies still come, ζ is null in JSON, '-' in the table."""
    monkeypatch.setattr(damped, "_assign", lambda roots, w, rigid: [None] * (len(w) - rigid))
    path = write(tmp_path, minimal_yaml())
    code, d, err = run_modal(capsys, path, "B_ring")
    assert code == 0
    assert d["damping_ratios"] == [None, None] and d["damped_frequencies_hz"] == [None, None]
    assert len(d["frequencies_rad_s"]) == 2 and all(w > 0 for w in d["frequencies_rad_s"])
    assert "warning: damped mode(s) 1, 2" in err and d["warnings"]
    assert main(["modal", path, "--engage", "B_ring"]) == 0
    out = capsys.readouterr()
    table = [line.split() for line in out.out.splitlines() if line.strip()[:1].isdigit()]
    assert [row[3] for row in table] == ["-", "-"]
    assert "warning: damped mode(s) 1, 2" in out.err


def test_jacobi_failure_falls_back_to_eigh_with_a_warning(monkeypatch):
    def fail(F):
        raise np.linalg.LinAlgError("one-sided Jacobi SVD did not converge")

    monkeypatch.setattr(la, "jacobi_svd", fail)
    t = pt.loads(minimal_yaml()).transmission
    g = structure.build_graph(t)
    full = structure.assemble(g)
    m = pm.modes(full, structure.reduce(full, structure.merge(g, ["B_ring"])))
    K, M = ring_held_KM(1.0e-4, 2.0e-5, 3.0e-3)
    np.testing.assert_allclose(
        m.omega, np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[1:]), rtol=1e-9
    )
    assert any("eigh" in w for w in m.warnings)
    assert np.all(np.isfinite(m.damping_ratios))


# -------------------------------------------------- 5. states that are not drives, campbell


@pytest.mark.parametrize("engage, dof", [((), 3), (("C_ro1",), 2)])
def test_neutral_states_report_several_rigid_body_modes(capsys, engage, dof):
    """ev-mst with nothing (or one brake) engaged: 3 (2) rigid-body modes, the rest elastic."""
    code, d, err = run_modal(capsys, "ev-mst", *engage)
    assert code == 0, err
    assert d["rigid_body_modes"] == dof
    n = len(d["coordinates"])
    assert len(d["frequencies_rad_s"]) == n - dof
    assert all(w > 0 for w in d["frequencies_rad_s"])
    assert len(d["damping_ratios"]) == n - dof  # one per elastic mode, not none
    assert all(z is not None and 0 < z < 1 for z in d["damping_ratios"])


def test_campbell_still_runs_on_the_undamped_modes(capsys):
    """Every ev-mst gear (7 ratios from 9 drive states) with its elastic frequencies, and
    each crossing where its set's mesh harmonic meets one: n = 60·f / (h·order)."""
    assert main(["campbell", "ev-mst", "--speed", "0:6000rpm", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [g["gear"] for g in d["gears"]] == [str(k) for k in range(1, 8)]
    assert sum(len(g["crossings"]) for g in d["gears"]) > 0
    for gear in d["gears"]:
        freqs = gear["frequencies_hz"]
        assert len(freqs) == 13 and all(f > 0 for f in freqs)  # 14 coordinates, 1 rigid
        order = {o["owner"]: o["order"] for o in gear["mesh_orders"]}
        for c in gear["crossings"]:
            assert 0 <= c["speed_rpm"] <= 6000
            assert c["frequency_hz"] == freqs[c["mode"] - 1]
            expected = 60 * c["frequency_hz"] / (c["harmonic"] * order[c["owner"]])
            assert c["speed_rpm"] == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("heavy, warned", [(1e20, False), (1e30, True)])
def test_heavy_bodies_beside_rigid_modes_are_flagged(tmp_path, capsys, heavy, warned):
    """ev-mst, C_ro1 (two rigid-body modes), cu2 and so2 made heavy: at 1e30 the lowest
    elastic frequency is not resolved (documented) and the run says so; at 1e20 it is (5e-12)
    and nothing is said. Either way the command succeeds."""
    data = yaml.safe_load(Path(presets.available()["ev-mst"]).read_text())
    for body in data["bodies"]:
        if body["id"] in ("cu2", "so2"):
            body["inertia"] = heavy
    code, d, err = run_modal(capsys, write(tmp_path, yaml.safe_dump(data)), "C_ro1")
    assert code == 0, err
    assert d["rigid_body_modes"] == 2
    assert ("warning: undamped mode(s) 1: frequency uncertain" in err) == warned

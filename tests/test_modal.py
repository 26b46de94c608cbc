"""Modal analysis (plantrain.analysis.modal, plantrain.analysis.campbell) against references made here.

Every expected value comes from outside plantrain's code: the paper's Section III.D numbers
and the README's consistent-model values, closed forms (two-inertia shaft, Kahraman's planet
mode, Rayleigh damping ratios, planetary mesh orders), and M and K matrices written out by
hand from the mesh deflections

    δ_s = r_s θ_s + r_p θ_p − (r_s + r_p) θ_c,   δ_r = r_r θ_r − r_p θ_p + (r_p − r_r) θ_c

(absolute rotations; K = Σ n·k·δδᵀ + shaft terms, M diagonal with n·I_p for lumped planets).
"""

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

import plantrain as pt
from plantrain import examples, structure
from plantrain.analysis.campbell import campbell, crossings, mesh_orders, teeth_from_radius
from plantrain.analysis.kinematics import analyse_state, rigid_model
from plantrain.analysis.modal import mac, modes
from plantrain.config.schema import Transmission
from plantrain.structure.graph import edges_of

ROOT = Path(__file__).resolve().parents[1]
SECTION3D = ROOT / "configs" / "paper_section3d.yaml"
EV_MST = ROOT / "plantrain" / "config" / "presets" / "ev-mst.yaml"


# --------------------------------------------------------------------------- helpers


def solve(source, engaged=(), planets="lumped"):
    t = pt.load(source).transmission if not isinstance(source, Transmission) else source
    g = structure.build_graph(t, planets=planets)
    full = structure.assemble(g)
    system = structure.reduce(full, structure.merge(g, engaged))
    return g, full, system, modes(full, system)


def simple_set_data(
    *,
    rs,
    rp,
    rr,
    Is,
    Ip,
    Ic,
    Ir,
    n,
    ksp,
    krp,
    ks,
    kc,
    csp=0.0,
    crp=0.0,
    cs=0.0,
    cc=0.0,
):
    """One simple set, ring brake B, sun and carrier tied to ground by shafts ks and kc."""
    return examples.simple_set(
        radii={"sun": rs, "planet": rp, "ring": rr},
        planets=n,
        inertias={"s": Is, "p": Ip, "c": Ic, "r": Ir},
        sun_planet={"stiffness": ksp, "damping": csp},
        ring_planet={"stiffness": krp, "damping": crp},
        shafts=[
            {"id": "ks", "between": ["s", "ground"], "stiffness": ks, "damping": cs},
            {"id": "kc", "between": ["c", "ground"], "stiffness": kc, "damping": cc},
        ],
        brakes=[{"id": "B", "body": "r"}],
        set_id="ps",
        title="single simple set, ring held, sun and carrier on shafts to ground",
    )


def transmission(data):
    """The validated transmission of a builder's data."""
    return pt.Drivetrain.from_dict(data).transmission


def lumped_KM(*, rs, rp, rr, Is, Ip, Ic, n, ksp, krp, ks, kc, **_):
    """K and M over (θ_s, θ_p, θ_c), ring held, written entry by entry."""
    a = rs + rp  # carrier arm of the sun mesh
    b = rp - rr  # carrier coefficient of the ring mesh
    K = np.array(
        [
            [n * ksp * rs**2 + ks, n * ksp * rs * rp, -n * ksp * rs * a],
            [n * ksp * rs * rp, n * ksp * rp**2 + n * krp * rp**2, -n * ksp * rp * a - n * krp * rp * b],
            [-n * ksp * rs * a, -n * ksp * rp * a - n * krp * rp * b, n * ksp * a**2 + n * krp * b**2 + kc],
        ]
    )  # fmt: skip
    M = np.diag([Is, n * Ip, Ic])
    return K, M


def individual_KM(*, rs, rp, rr, Is, Ip, Ic, n, ksp, krp, ks, kc, **_):
    """K and M over (θ_s, θ_p1 … θ_pn, θ_c), ring held: one sun and one ring mesh per planet."""
    N = n + 2
    K = np.zeros((N, N))
    for k in range(n):
        d_s = np.zeros(N)
        d_s[0], d_s[1 + k], d_s[-1] = rs, rp, -(rs + rp)
        d_r = np.zeros(N)
        d_r[1 + k], d_r[-1] = -rp, rp - rr
        K += ksp * np.outer(d_s, d_s) + krp * np.outer(d_r, d_r)
    K[0, 0] += ks
    K[-1, -1] += kc
    M = np.diag([Is, *([Ip] * n), Ic])
    return K, M


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.abs(a - b) / np.abs(b)


# Own numbers for a four-planet set (ring = sun + 2·planet).
OWN = dict(
    rs=0.03, rp=0.02, rr=0.07, Is=2.0e-4, Ip=5.0e-5, Ic=3.0e-3, Ir=1.0e-2,
    n=4, ksp=3.0e8, krp=4.0e8, ks=2.0e6, kc=5.0e6,
)  # fmt: skip

# Table II, set 1, with k_su = k_pcu = 1e8 (README item 2); I_c = I_pc1 − 3·I_p1 (item 1).
PAPER_3D = dict(
    rs=0.0239, rp=0.0239, rr=0.0716, Is=9.614e-5, Ip=9.614e-5, Ic=0.0026 - 3 * 9.614e-5,
    Ir=0.0132, n=3, ksp=2.56e8, krp=3.87e8, ks=1.0e8, kc=1.0e8,
)  # fmt: skip


# ------------------------------------------------------------------ 1. Section III.D


@pytest.fixture(scope="module")
def section3d():
    return solve(SECTION3D, ["C_ru1"])


def test_section3d_matches_paper_within_one_percent(section3d):
    """Paper: 61.55, 213.864, 1022.118 "kHz", really krad/s (README item 2)."""
    *_, m = section3d
    assert m.rigid_body_modes == 0
    assert len(m.omega) == 3
    paper = np.array([61.55, 213.864, 1022.118]) * 1e3
    assert np.all(rel(m.omega, paper) < 0.01)
    np.testing.assert_allclose(m.frequencies_hz, m.omega / (2 * np.pi), rtol=1e-15)


def test_section3d_matches_consistent_model_within_point_one_percent(section3d):
    """README item 2: the consistent (absolute-coordinate) model gives 61.70, 212.52, 1022.12."""
    *_, m = section3d
    readme = np.array([61.70, 212.52, 1022.12]) * 1e3
    assert np.all(rel(m.omega, readme) < 1e-3)


def test_section3d_matches_hand_built_matrices(section3d):
    _, _, system, m = section3d
    K, M = lumped_KM(**PAPER_3D)
    np.testing.assert_allclose(system.M, M, rtol=1e-12, atol=0)
    np.testing.assert_allclose(system.K, K, rtol=1e-12, atol=1e-12 * np.abs(K).max())
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    np.testing.assert_allclose(m.omega, np.sqrt(w2), rtol=1e-9)


def test_section3d_shapes_have_the_papers_character(section3d):
    """Paper's F_3dof (planet relative to carrier): mode 1 planet, mode 3 sun, and mode 2
    planet against carrier at about −0.95. Compared with the planet made relative."""
    *_, m = section3d
    s, p, c = m.shapes
    p_rel = p - c
    assert np.argmax(np.abs([s[0], p_rel[0], c[0]])) == 1
    assert np.argmax(np.abs([s[2], p_rel[2], c[2]])) == 0
    assert -1.2 < c[1] / p_rel[1] < -0.8
    assert abs(s[1] / p_rel[1]) < 0.05


# ------------------------------------------------------- 2. rigid-body modes, all states


# Table II radii of the ev-mst preset; coordinates in its body order.
EV_NAMES = [f"{b}{s}" for s in ("u1", "u2", "o1", "o2") for b in "spcr"]
EV_RADII = {
    "u1": (0.0239, 0.0239, 0.0716),
    "u2": (0.0358, 0.0119, 0.0597),
    "o1": (0.0239, 0.0239, 0.0716),
    "o2": (0.0358, 0.0119, 0.0597),
}
EV_SHAFTS = [("su1", "su2"), ("cu1", "cu2"), ("cu2", "co1"), ("so1", "so2"), ("co1", "co2")]
EV_ELEMENTS = {
    "C_cu": ("cu2", "su2"),
    "C_co": ("co1", "so1"),
    "C_ru1": ("ru1", None),
    "C_ru2": ("ru2", None),
    "C_ro1": ("ro1", None),
    "C_ro2": ("ro2", None),
}


def ev_constraint_rows():
    """Mesh (eq. 6) and shaft rows over the 16 absolute coordinates, by hand."""
    idx = {n: i for i, n in enumerate(EV_NAMES)}
    rows = []
    for sid, (rs, rp, rr) in EV_RADII.items():
        s, p, c, r = (idx[f"{b}{sid}"] for b in "spcr")
        d_s = np.zeros(16)
        d_s[[s, p, c]] = rs, rp, -(rs + rp)
        d_r = np.zeros(16)
        d_r[[r, p, c]] = rr, -rp, rp - rr
        rows += [d_s, d_r]
    for a, b in EV_SHAFTS:
        d = np.zeros(16)
        d[idx[a]], d[idx[b]] = 1.0, -1.0
        rows.append(d)
    return np.array(rows)


def engagement_rows(engaged):
    idx = {n: i for i, n in enumerate(EV_NAMES)}
    rows = []
    for e in engaged:
        a, b = EV_ELEMENTS[e]
        d = np.zeros(16)
        d[idx[a]] = 1.0
        if b is not None:
            d[idx[b]] = -1.0
        rows.append(d)
    return np.array(rows).reshape(len(rows), 16)


@pytest.fixture(scope="module")
def ev():
    t = pt.load("ev-mst").transmission
    g = structure.build_graph(t)
    return t, g, structure.assemble(g)


def test_rigid_body_modes_equal_kinematic_dof_in_all_64_states(ev):
    """Flexible-shaft kinematic dof = 16 − rank([R; D; E]) (E: the engaged elements' rows),
    and the reduced system has 16 − rank(E) coordinates."""
    _, g, full = ev
    assert list(full.coordinates) == EV_NAMES
    RD = ev_constraint_rows()
    all_states = list(structure.states(g))
    assert len(all_states) == 64
    rm = rigid_model(g)
    kinds = set()
    for state in all_states:
        E = engagement_rows(state)
        n_reduced = 16 - np.linalg.matrix_rank(E) if len(E) else 16
        dof = 16 - np.linalg.matrix_rank(np.vstack([RD, E]))
        system = structure.reduce(full, structure.merge(g, state))
        m = modes(full, system, damped=False)
        assert len(system.coordinates) == n_reduced, state
        assert m.rigid_body_modes == dof, state
        assert len(m.omega) + m.rigid_body_modes == n_reduced, state
        assert np.all(m.omega > 0), state
        # the dropped eigenvalues are the near-zero ones, the kept ones are not
        w2 = scipy.linalg.eigh(system.K, system.M, eigvals_only=True)
        assert np.all(np.abs(w2[:dof]) < 1e-6 * w2[-1]), state
        assert w2[dof] > 1e-6 * w2[-1], state
        kinds.add(analyse_state(rm, state).kind)
    assert {"tie-up", "drive", "neutral", "output-held"} <= kinds


@pytest.mark.parametrize(
    "state, kind, n_reduced, dof",
    [
        (("C_co", "C_ru1"), "drive", 14, 1),  # gear 1: the whole train turns
        (("C_cu", "C_ru1"), "tie-up", 14, 1),  # input locked, overdrive still free
        (("C_cu", "C_ru1", "C_ru2"), "tie-up", 13, 1),
        (("C_co", "C_cu", "C_ru1"), "tie-up", 13, 0),
        (tuple(EV_ELEMENTS), "tie-up", 10, 0),
    ],
)
def test_tie_up_and_drive_states_count_every_coordinate(ev, state, kind, n_reduced, dof):
    _, g, full = ev
    assert analyse_state(rigid_model(g), state).kind == kind
    system = structure.reduce(full, structure.merge(g, state))
    m = modes(full, system)
    assert len(system.coordinates) == n_reduced
    assert m.rigid_body_modes == dof
    assert len(m.omega) + m.rigid_body_modes == n_reduced
    assert m.shapes.shape == (n_reduced, n_reduced - dof)
    assert len(m.damping_ratios) == len(m.damped_omega) == n_reduced - dof


# --------------------------------------------------- 3. two-inertia shaft, energy shares

TWO_INERTIA = examples.two_inertias(
    0.02,
    0.05,
    clutch=False,
    stiffness=1.0e4,
    kinds=("shaft", "other"),
    title="two inertias on one shaft",
)


def test_two_inertia_shaft_closed_form():
    t = transmission(TWO_INERTIA)
    assert t.planetary_sets == []
    _, _, system, m = solve(t)
    I1, I2, k = 0.02, 0.05, 1.0e4
    assert m.rigid_body_modes == 1
    assert len(m.omega) == 1
    np.testing.assert_allclose(m.omega[0], math.sqrt(k * (1 / I1 + 1 / I2)), rtol=1e-12)
    # the elastic mode: φ_a / φ_b = −I2 / I1, φᵀMφ = 1
    phi = m.shapes[:, 0]
    np.testing.assert_allclose(phi[0] / phi[1], -I2 / I1, rtol=1e-12)
    np.testing.assert_allclose(I1 * phi[0] ** 2 + I2 * phi[1] ** 2, 1.0, rtol=1e-12)
    # all strain in the shaft; kinetic shares I2/(I1+I2) and I1/(I1+I2)
    np.testing.assert_allclose(m.strain_shares["k"], [1.0], rtol=1e-12)
    np.testing.assert_allclose(m.kinetic_shares["a"], [I2 / (I1 + I2)], rtol=1e-12)
    np.testing.assert_allclose(m.kinetic_shares["b"], [I1 / (I1 + I2)], rtol=1e-12)


def test_energy_shares_sum_to_one_in_ev_mst_gear(ev):
    t, g, full = ev
    system = structure.reduce(full, structure.merge(g, ["C_ru1", "C_ro1"]))
    m = modes(full, system)
    n_modes = len(m.omega)
    assert n_modes == 13
    meshes = [
        f"{s}.{name}" for s in ("u1", "u2", "o1", "o2") for name in ("sun_planet", "ring_planet")
    ]
    assert set(m.strain_shares) == set(meshes) | {s.id for s in t.shafts}
    assert set(m.kinetic_shares) == set(EV_NAMES)
    strain = np.array(list(m.strain_shares.values()))
    kinetic = np.array(list(m.kinetic_shares.values()))
    assert strain.shape == (len(meshes) + len(t.shafts), n_modes)
    assert np.all(strain >= 0) and np.all(kinetic >= 0)
    np.testing.assert_allclose(strain.sum(axis=0), 1.0, rtol=1e-9)
    np.testing.assert_allclose(kinetic.sum(axis=0), 1.0, rtol=1e-9)
    # held rings carry no kinetic energy
    assert np.all(m.kinetic_shares["ru1"] == 0) and np.all(m.kinetic_shares["ro1"] == 0)


# ------------------------------------------- 4. single set, lumped and individual planets


@pytest.fixture(scope="module")
def own_set():
    return transmission(simple_set_data(**OWN))


def test_lumped_set_matches_hand_matrices(own_set):
    _, _, system, m = solve(own_set, ["B"])
    assert system.coordinates == ("s", "p", "c")
    K, M = lumped_KM(**OWN)
    np.testing.assert_allclose(system.M, M, rtol=1e-12, atol=0)
    np.testing.assert_allclose(system.K, K, rtol=1e-12, atol=1e-12 * np.abs(K).max())
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    assert m.rigid_body_modes == 0
    np.testing.assert_allclose(m.omega, np.sqrt(w2), rtol=1e-9)
    # shapes mass-normalised and K-orthogonal against the hand matrices
    phi = m.shapes
    np.testing.assert_allclose(phi.T @ M @ phi, np.eye(3), atol=1e-9)
    np.testing.assert_allclose(phi.T @ K @ phi, np.diag(m.omega**2), rtol=1e-9, atol=1e-6 * w2[-1])
    # body shapes: the held ring is zero, the rest equal the reduced shapes
    np.testing.assert_allclose(m.body_shapes[[0, 1, 2]], phi, rtol=0, atol=0)
    assert np.all(m.body_shapes[3] == 0)


@pytest.fixture(scope="module")
def own_individual(own_set):
    return solve(own_set, ["B"], planets="individual")


def test_individual_planets_match_hand_matrices(own_individual):
    n = OWN["n"]
    _, _, system, m = own_individual
    # sun, n planets, carrier (the ring is held)
    assert system.coordinates == ("s", *[f"p.{k + 1}" for k in range(n)], "c")
    assert len(system.coordinates) == 2 + n
    K, M = individual_KM(**OWN)
    np.testing.assert_allclose(system.M, M, rtol=1e-12, atol=0)
    np.testing.assert_allclose(system.K, K, rtol=1e-12, atol=1e-12 * np.abs(K).max())
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    np.testing.assert_allclose(m.omega, np.sqrt(w2), rtol=1e-9)


def test_individual_planets_show_kahraman_planet_mode(own_set, own_individual):
    """ω² = (k_sp + k_rp) r_p² / I_p with multiplicity n − 1; sun and carrier still."""
    n, rp, Ip = OWN["n"], OWN["rp"], OWN["Ip"]
    w_planet = math.sqrt((OWN["ksp"] + OWN["krp"]) * rp**2 / Ip)
    _, _, _, m = own_individual
    _, _, _, lumped = solve(own_set, ["B"])
    is_planet = rel(m.omega, w_planet) < 1e-9
    assert is_planet.sum() == n - 1
    # the remaining frequencies are the lumped model's
    np.testing.assert_allclose(m.omega[~is_planet], lumped.omega, rtol=1e-9)
    # planet-mode shapes: sun and carrier entries zero, planet entries summing to zero
    shapes = m.shapes[:, is_planet]
    scale = np.abs(shapes).max()
    assert np.all(np.abs(shapes[0]) < 1e-9 * scale)
    assert np.all(np.abs(shapes[-1]) < 1e-9 * scale)
    assert np.all(np.abs(shapes[1:-1].sum(axis=0)) < 1e-9 * scale)
    # the other modes move all planets alike (in phase), as the lumped coordinate does
    others = m.shapes[:, ~is_planet]
    np.testing.assert_allclose(others[1:-1], np.broadcast_to(others[1], (n, 3)), atol=1e-9 * scale)


# -------------------------------------------------------------------------- 5. damping


def proportional_yaml(beta, source=EV_MST):
    """The file with every mesh and shaft damping set to β·k (so C = βK exactly)."""
    data = yaml.safe_load(Path(source).read_text())
    for ps in data["planetary_sets"]:
        for mesh in ps["meshes"].values():
            mesh["damping"] = beta * float(mesh["stiffness"])
    for s in data["shafts"]:
        s["damping"] = beta * float(s["stiffness"])
    return pt.loads(yaml.safe_dump(data)).transmission


def test_stiffness_proportional_damping_from_yaml_single_set():
    beta = 1.0e-6
    params = dict(OWN)
    params.update(
        csp=beta * OWN["ksp"], crp=beta * OWN["krp"], cs=beta * OWN["ks"], cc=beta * OWN["kc"]
    )
    _, _, system, m = solve(transmission(simple_set_data(**params)), ["B"])
    np.testing.assert_allclose(system.C, beta * system.K, rtol=1e-12, atol=1e-15)
    zeta = beta * m.omega / 2
    np.testing.assert_allclose(m.damping_ratios, zeta, rtol=1e-6)
    np.testing.assert_allclose(m.damped_omega, m.omega * np.sqrt(1 - zeta**2), rtol=1e-6)


def test_stiffness_proportional_damping_from_yaml_ev_mst():
    """13 elastic modes and one rigid-body mode (gear 1)."""
    beta = 1.0e-6
    _, _, system, m = solve(proportional_yaml(beta), ["C_co", "C_ru1"])
    np.testing.assert_allclose(system.C, beta * system.K, rtol=1e-12, atol=1e-15)
    assert m.rigid_body_modes == 1 and len(m.omega) == 13
    zeta = beta * m.omega / 2
    np.testing.assert_allclose(m.damping_ratios, zeta, rtol=1e-6)
    np.testing.assert_allclose(m.damped_omega, m.omega * np.sqrt(1 - zeta**2), rtol=1e-6)


@pytest.mark.parametrize(
    "source, state, alpha, beta",
    [
        (SECTION3D, ["C_ru1"], 1.0e3, 1.0e-7),
        (SECTION3D, ["C_ru1"], 3.0e4, 0.0),
        (EV_MST, ["C_co", "C_ru1"], 100.0, 1.0e-6),
        (EV_MST, ["C_ro1", "C_ru1"], 300.0, 0.0),
    ],
    ids=["3d-alpha-beta", "3d-alpha", "ev-gear1-alpha-beta", "ev-gear4-alpha"],
)
def test_rayleigh_damping_underdamped(source, state, alpha, beta):
    """C = αM + βK set by hand: ζ_i = α/(2ω_i) + βω_i/2."""
    _, full, system, undamped = solve(source, state)
    damped_system = dataclasses.replace(system, C=alpha * system.M + beta * system.K)
    m = modes(full, damped_system)
    np.testing.assert_allclose(m.omega, undamped.omega, rtol=1e-12)
    zeta = alpha / (2 * m.omega) + beta * m.omega / 2
    assert np.all(zeta < 1)
    np.testing.assert_allclose(m.damping_ratios, zeta, rtol=1e-6)
    np.testing.assert_allclose(m.damped_omega, m.omega * np.sqrt(1 - zeta**2), rtol=1e-6)


@pytest.mark.parametrize(
    "source, state, alpha, beta",
    [
        # modes 2 and 3 overdamped (ζ = 2.1, 10.2), mode 1 not
        (SECTION3D, ["C_ru1"], 0.0, 2.0e-5),
        # mode 1 overdamped (ζ = 2.43, 0.71, 0.15)
        (SECTION3D, ["C_ru1"], 3.0e5, 0.0),
        # every mode overdamped, ζ = 1.93, 1.53, 5.21: the roots of modes 1 and 3 do not nest
        (SECTION3D, ["C_ru1"], 2.0e5, 1.0e-5),
        # modes 1 and 3 overdamped (ζ = 1.31, 0.67, 1.61)
        (SECTION3D, ["C_ru1"], 1.5e5, 3.0e-6),
        # a drive state: its rigid-body mode has roots 0 and −α; mode 1 overdamped (ζ = 1.08)
        (EV_MST, ["C_co", "C_ru1"], 5.0e3, 0.0),
    ],
    ids=[
        "3d-beta-modes-2-3",
        "3d-alpha-mode-1",
        "3d-alpha-beta-all-modes",
        "3d-alpha-beta-modes-1-3",
        "ev-gear1-alpha-rigid-mode",
    ],
)
def test_rayleigh_damping_overdamped(source, state, alpha, beta):
    """Overdamped modes (ζ > 1) keep ζ_i = α/(2ω_i) + βω_i/2, aligned with omega, and
    damped_omega = 0."""
    _, full, system, _ = solve(source, state)
    m = modes(full, dataclasses.replace(system, C=alpha * system.M + beta * system.K))
    zeta = alpha / (2 * m.omega) + beta * m.omega / 2
    assert np.any(zeta > 1)
    np.testing.assert_allclose(m.damping_ratios, zeta, rtol=1e-6)
    over = zeta > 1
    assert np.all(m.damped_omega[over] == 0)
    np.testing.assert_allclose(
        m.damped_omega[~over], m.omega[~over] * np.sqrt(1 - zeta[~over] ** 2), rtol=1e-6
    )


# ---------------------------------------------------------------------------- 6. MAC


def test_mac_of_hand_vectors():
    a = np.array([[1.0, 0.0], [0.0, 1.0]])
    b = np.array([[1.0, 2.0, -3.0], [1.0, 0.0, 0.0]])
    expected = np.array([[0.5, 1.0, 1.0], [0.5, 0.0, 0.0]])  # |aᵀb|² / (aᵀa · bᵀb)
    np.testing.assert_allclose(mac(a, b), expected, rtol=1e-15)
    v = np.array([[1.0], [-2.0], [0.5]])
    np.testing.assert_allclose(mac(v, -3 * v), [[1.0]], rtol=1e-15)  # sign and scale free


def test_mac_of_one_state_with_itself(ev):
    _, g, full = ev
    m = modes(full, structure.reduce(full, structure.merge(g, ["C_co", "C_ru1"])))
    M = mac(m.body_shapes, m.body_shapes)
    assert M.shape == (13, 13)
    np.testing.assert_allclose(np.diag(M), 1.0, rtol=1e-12)
    np.testing.assert_allclose(M, M.T, atol=1e-15)
    assert np.all(M >= 0) and np.all(M <= 1 + 1e-12)
    # the body shapes are mass-orthonormal over the full coordinates: Φᵀ·M_full·Φ = I
    np.testing.assert_allclose(
        m.body_shapes.T @ np.diag(full.inertia) @ m.body_shapes, np.eye(13), atol=1e-9
    )


def test_mac_between_neighbouring_gears(ev):
    _, g, full = ev
    m1 = modes(full, structure.reduce(full, structure.merge(g, ["C_co", "C_ru1"])))
    m2 = modes(full, structure.reduce(full, structure.merge(g, ["C_co", "C_ru2"])))
    assert m1.bodies == m2.bodies
    M = mac(m1.body_shapes, m2.body_shapes)
    assert M.shape == (len(m1.omega), len(m2.omega)) == (13, 13)
    assert np.all(M >= 0) and np.all(M <= 1 + 1e-12)  # NaN fails both
    # the definition, |φ1ᵀφ2|² / (φ1ᵀφ1 · φ2ᵀφ2), entry by entry
    for i in range(13):
        for j in range(13):
            a, b = m1.body_shapes[:, i], m2.body_shapes[:, j]
            assert M[i, j] == pytest.approx(
                (a @ b) ** 2 / ((a @ a) * (b @ b)), rel=1e-12, abs=1e-15
            )


# ------------------------------------------------------------------------- 7. Campbell

ZS, ZP, ZR = 30, 21, 72
TOOTHED = examples.simple_set(
    teeth={"sun": ZS, "planet": ZP, "ring": ZR},
    module=1.5e-3,
    inertias={"s": 2.0e-4, "p": 4.0e-5, "c": 3.0e-3, "r": 1.0e-2},
    sun_planet={"stiffness": 3.0e8},
    ring_planet={"stiffness": 4.0e8},
    brakes=[{"id": "B", "body": "r"}],
    set_id="ps",
    title="one simple set with teeth, sun in, carrier out, ring held",
)


@pytest.fixture(scope="module")
def toothed():
    t = transmission(TOOTHED)
    g = structure.build_graph(t)
    state = analyse_state(rigid_model(g), ["B"])
    return g, state


def test_mesh_order_of_a_toothed_set(toothed):
    g, state = toothed
    assert state.kind == "drive"
    w_in, w_r = 1.0, 0.0
    w_c = w_in / (1 + ZR / ZS)
    assert state.speeds["c"] == pytest.approx(w_c, rel=1e-12)
    assert state.speeds["r"] == 0
    order_ring = ZR * abs(w_r - w_c) / w_in
    order_sun = ZS * abs(w_in - w_c) / w_in
    assert order_ring == pytest.approx(order_sun, rel=1e-12)  # 72·30/102 = 21.18
    orders = mesh_orders(edges_of(g, "mesh"), state, module=1.5e-3)
    assert len(orders) == 1  # both meshes of a simple set share one frequency
    o = orders[0]
    assert o.owner == "ps" and not o.derived_teeth
    assert o.order == pytest.approx(order_ring, rel=1e-12)


def test_crossings_at_60_f_over_h_order(toothed):
    g, state = toothed
    (o,) = mesh_orders(edges_of(g, "mesh"), state, module=1.5e-3)
    order = ZR * (1 / (1 + ZR / ZS))
    freqs = [1000.0, 2500.0]
    lo, hi = 0.0, 3000.0
    found = crossings([o], freqs, (lo, hi), harmonics=3)
    expected = sorted(
        (60 * f / (h * order), h, k + 1)
        for h in (1, 2, 3)
        for k, f in enumerate(freqs)
        if lo <= 60 * f / (h * order) <= hi
    )
    assert len(found) == len(expected) == 4  # 1000 Hz at h = 1, 2, 3; 2500 Hz at h = 3
    for c, (rpm, h, mode) in zip(found, expected):
        assert c.speed_rpm == pytest.approx(rpm, rel=1e-12)
        assert (c.harmonic, c.mode, c.owner) == (h, mode, "ps")
        assert c.frequency_hz == freqs[mode - 1]


def test_campbell_data_of_one_gear(toothed):
    """campbell() gathers one gear's orders and crossings (the same as the two functions
    give) with its range and harmonics in a frozen result."""
    g, state = toothed
    freqs = [1000.0, 2500.0]
    c = campbell(edges_of(g, "mesh"), [("1", state, freqs)], (0, 3000), harmonics=3, module=1.5e-3)
    assert c.speed_rpm == (0.0, 3000.0) and c.harmonics == 3
    (gear,) = c.gears
    assert (gear.gear, gear.engaged, gear.frequencies_hz) == ("1", ("B",), (1000.0, 2500.0))
    assert gear.ratio == pytest.approx(1 + ZR / ZS, rel=1e-12)
    (o,) = gear.orders
    assert o.owner == "ps" and o.order == pytest.approx(ZR / (1 + ZR / ZS), rel=1e-12)
    assert gear.crossings == tuple(crossings([o], freqs, (0.0, 3000.0), harmonics=3))
    assert len(gear.crossings) == 4
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.harmonics = 2  # type: ignore[misc]


def test_crossings_with_the_sets_own_modes(toothed):
    g, state = toothed
    full = structure.assemble(g)
    m = modes(full, structure.reduce(full, structure.merge(g, ["B"])), damped=False)
    # sun, planet, carrier (ring held) less two independent mesh rows: one rigid-body mode
    assert m.rigid_body_modes == 1 and len(m.omega) == 2
    orders = mesh_orders(edges_of(g, "mesh"), state, module=1.5e-3)
    order = ZS * (1 - 1 / (1 + ZR / ZS))
    found = crossings(orders, list(m.frequencies_hz), (0.0, 1.0e6), harmonics=2)
    assert len(found) == 2 * len(m.omega)
    for c in found:
        f = m.frequencies_hz[c.mode - 1]
        assert c.speed_rpm == pytest.approx(60 * f / (c.harmonic * order), rel=1e-12)


def test_teeth_from_radius():
    # 2·0.0239 / (1.5e-3·cos 20°) = 33.9
    assert 2 * 0.0239 / (1.5e-3 * math.cos(math.radians(20))) == pytest.approx(33.91, abs=0.01)
    assert teeth_from_radius(0.0239, 1.5e-3) == 34
    assert teeth_from_radius(0.0358, 1.5e-3) == 51  # 50.8
    assert teeth_from_radius(0.0716, 1.5e-3) == 102  # 101.6


def test_derived_teeth_mesh_orders_of_ev_mst_gear_1(ev):
    """Gear 1 (C_co + C_ru1): ring u1 held, so ω_cu1 = r_s/(r_s + r_r); the rigid shafts
    carry sun and carrier speeds to set u2."""
    _, g, _ = ev
    state = analyse_state(rigid_model(g), ["C_co", "C_ru1"])
    orders = {o.owner: o for o in mesh_orders(edges_of(g, "mesh"), state, module=1.5e-3)}
    w_c = 0.0239 / (0.0239 + 0.0716)
    assert set(orders) == {"u1", "u2"}
    assert orders["u1"].derived_teeth and orders["u1"].teeth == 34
    assert orders["u1"].order == pytest.approx(34 * (1 - w_c), rel=1e-9)
    assert orders["u2"].teeth == 51
    assert orders["u2"].order == pytest.approx(51 * (1 - w_c), rel=1e-9)


# ------------------------------------------------------------------------------- CLI


def test_cli_modal_json(cli, repo_root):
    r = cli("modal", "configs/paper_section3d.yaml", "--engage", "C_ru1", "--json", cwd=repo_root)
    assert r.code == 0, r.err
    d = json.loads(r.out)
    for key in (
        "engaged",
        "coordinates",
        "rigid_body_modes",
        "frequencies_hz",
        "frequencies_rad_s",
        "damping_ratios",
        "shapes",
    ):
        assert key in d, key
    assert d["engaged"] == ["C_ru1"]
    assert d["coordinates"] == ["su1", "pu1", "cu1"]
    assert d["rigid_body_modes"] == 0
    w = np.array(d["frequencies_rad_s"])
    assert np.all(rel(w, np.array([61.70, 212.52, 1022.12]) * 1e3) < 1e-3)
    np.testing.assert_allclose(d["frequencies_hz"], w / (2 * np.pi), rtol=1e-12)
    assert len(d["damping_ratios"]) == 3
    assert np.array(d["shapes"]).shape == (3, 3)


def test_cli_modal_all_gears_json(cli, repo_root):
    r = cli("modal", "ev-mst", "--all-gears", "--json", cwd=repo_root)
    assert r.code == 0, r.err
    d = json.loads(r.out)
    assert list(d) == ["gears"]
    assert len(d["gears"]) == 9
    for gear in d["gears"]:
        n = len(gear["coordinates"])
        assert len(gear["frequencies_hz"]) + gear["rigid_body_modes"] == n
        assert gear["rigid_body_modes"] == 1  # a drive state of ev-mst turns as a whole
    assert all("mac_with_previous" in gear for gear in d["gears"][1:])


def test_cli_campbell_writes_png(cli, repo_root, tmp_path):
    out = tmp_path / "c.png"
    r = cli("campbell", "ev-mst", "--speed", "0:6000rpm", "-o", str(out), cwd=repo_root)
    assert r.code == 0, r.err
    assert out.exists() and out.stat().st_size > 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

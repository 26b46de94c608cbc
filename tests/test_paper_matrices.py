"""The ev-mst preset against the paper's own formulas (Section III, eqs. 3-12, Table II).

Every reference matrix here is built entry by entry from the paper's printed formulas and
the Table II numbers typed below, not from plantrain. Only the five shaft stiffnesses and
dampings, which the paper does not give, are read from the preset (``t.shafts``) as data.

On eq. (9): the potential energy V_f printed just above it couples the carrier segment k_pc
between cu2 and co1, i.e. at (u2 rows, o1 columns) of the off-diagonal block K_f1. Eq. (9)
as printed, K_f1 = [[O, K_fu1 - K_fu2], [O, O]], puts the -k_pc entry at (u1 rows, o2
columns), i.e. at (cu1, co2). That K_f does not follow from V_f and does not even annihilate
a rigid rotation of the whole transmission (row cu1 sums to -k_pc). The correct block is
K_f1 = [[O, O], [K_fu1 - K_fu2, O]]. These tests follow V_f. (Also: eq. (8)'s "i = u, c"
means i = u, o; eq. (11)'s O_8x4, O_4x2 mean O_8x8, O_4x4.)
"""

import numpy as np
import pytest

import plantrain as pt
from plantrain import structure

NAMES = [f"{b}{s}" for s in ("u1", "u2", "o1", "o2") for b in "spcr"]
IDX = {n: i for i, n in enumerate(NAMES)}

# Table II; the overdrive sets o1, o2 copy the underdrive sets 1, 2. Table II's second
# "I_pc1" (0.0061) is I_pc2.
SET1 = dict(rs=0.0239, rp=0.0239, rr=0.0716, Is=9.614e-5, Ip=9.614e-5, Ipc=0.0026, Ir=0.0132)
SET2 = dict(rs=0.0358, rp=0.0119, rr=0.0597, Is=4.927e-4, Ip=5.864e-6, Ipc=0.0061, Ir=0.0082)
SETS = {"u1": SET1, "u2": SET2, "o1": SET1, "o2": SET2}
K_SP, K_RP, C_SP, C_RP = 2.56e8, 3.87e8, 820.0, 820.0

# The five shaft terms of V_f, as printed: 1/2 k (q_a - q_b)^2.
VF_PAIRS = {
    "k_su": ("su1", "su2"),
    "k_pcu": ("cu1", "cu2"),
    "k_pc": ("cu2", "co1"),
    "k_so": ("so1", "so2"),
    "k_pco": ("co1", "co2"),
}


@pytest.fixture(scope="module")
def t():
    return pt.load("ev-mst").transmission


@pytest.fixture(scope="module")
def full(t):
    return structure.assemble(structure.build_graph(t))


def shaft_values(t, attr):
    return {s.id: getattr(s, attr) for s in t.shafts}


def close(actual, desired):
    scale = np.abs(desired).max() or 1.0
    np.testing.assert_allclose(actual, desired, rtol=1e-9, atol=1e-9 * scale)


def eq8_block(rs, rp, rr, ksp, krp):
    """The 4x4 K_cij of eq. (8) (or C_cij of eq. (12) with c for k), 3 planets."""
    k1 = 3 * ksp * rs**2
    k2 = 3 * ksp * rs * rp
    k3 = -3 * ksp * rs * (rp + rs)
    k4 = 3 * (ksp + krp) * rp**2
    k5 = -3 * rp * ksp * (rp + rs) - 3 * rp * krp * (rp - rr)
    k6 = -3 * krp * rp * rr
    k7 = 3 * ksp * (rp + rs) ** 2 + 3 * krp * (rp - rr) ** 2
    k8 = 3 * krp * rr * (rp - rr)
    k9 = 3 * krp * rr**2
    return np.array([[k1, k2, k3, 0], [k2, k4, k5, k6], [k3, k5, k7, k8], [0, k6, k8, k9]])


def paper_mesh_matrix(ksp, krp):
    """Block diagonal of eq. (8) per set (eq. 12 with damping coefficients)."""
    out = np.zeros((16, 16))
    for j, p in enumerate(SETS.values()):
        out[4 * j : 4 * j + 4, 4 * j : 4 * j + 4] = eq8_block(p["rs"], p["rp"], p["rr"], ksp, krp)
    return out


def hessian_of_vf(values):
    """Hessian of V_f = sum 1/2 k (q_a - q_b)^2, by polarisation (exact for a quadratic)."""

    def vf(q):
        return sum(0.5 * values[s] * (q[IDX[a]] - q[IDX[b]]) ** 2 for s, (a, b) in VF_PAIRS.items())

    e = np.eye(16)
    H = np.zeros((16, 16))
    for i in range(16):
        for j in range(16):
            H[i, j] = vf(e[i] + e[j]) - vf(e[i]) - vf(e[j])
    return H


def eq9_printed(v, corrected=False):
    """K_f assembled from eq. (9)'s blocks as printed (or with K_f1 moved where V_f puts it)."""
    Z = np.zeros((4, 4))  # O_4x4
    Kfu1 = np.diag([v["k_su"], 0, v["k_pcu"], 0])
    Kfu2 = np.diag([v["k_su"], 0, v["k_pcu"] + v["k_pc"], 0])
    Kfo1 = np.diag([v["k_so"], 0, v["k_pco"], 0])
    Kfo2 = np.diag([v["k_so"], 0, v["k_pco"] + v["k_pc"], 0])
    Kfu = np.block([[Kfu1, -Kfu1], [-Kfu1, Kfu2]])
    Kfo = np.block([[Kfo2, -Kfo1], [-Kfo1, Kfo1]])
    if corrected:
        Kf1 = np.block([[Z, Z], [Kfu1 - Kfu2, Z]])
    else:
        Kf1 = np.block([[Z, Kfu1 - Kfu2], [Z, Z]])
    return np.block([[Kfu, Kf1], [Kf1.T, Kfo]])


def paper_R():
    """Eq. (6): rows (r_s, r_p, -(r_s+r_p), 0) and (0, -r_p, r_p - r_r, r_r) per set."""
    R = np.zeros((8, 16))
    for j, p in enumerate(SETS.values()):
        rs, rp, rr = p["rs"], p["rp"], p["rr"]
        R[2 * j, 4 * j : 4 * j + 4] = [rs, rp, -(rs + rp), 0]
        R[2 * j + 1, 4 * j : 4 * j + 4] = [0, -rp, rp - rr, rr]
    return R


def test_coordinates_are_the_papers(full):
    """Coordinate order of eq. (1): q_u1, q_u2, q_o1, q_o2, each (s, p, c, r)."""
    assert list(full.coordinates) == NAMES


def test_preset_shafts_join_the_bodies_of_vf(t):
    """Each preset shaft spans the pair of bodies its term in the paper's V_f names."""
    assert {s.id: tuple(s.between) for s in t.shafts} == VF_PAIRS


def test_eq9_as_printed_contradicts_vf(t):
    """Eq. (9) differs from the Hessian of V_f exactly at (cu1, co2) and (cu2, co1).

    Moving K_fu1 - K_fu2 to the (u2, o1) block of K_f1 makes it agree with V_f; the printed
    K_f does not even give zero torque under a rigid rotation of all 16 bodies.
    """
    v = shaft_values(t, "stiffness")
    H = hessian_of_vf(v)
    printed = eq9_printed(v)
    diff = np.argwhere(~np.isclose(printed, H, rtol=1e-12, atol=0))
    wrong = {(NAMES[i], NAMES[j]) for i, j in diff}
    assert wrong == {("cu1", "co2"), ("co2", "cu1"), ("cu2", "co1"), ("co1", "cu2")}
    close(eq9_printed(v, corrected=True), H)
    close(H @ np.ones(16), np.zeros(16))
    assert abs((printed @ np.ones(16))[IDX["cu1"]] + v["k_pc"]) < 1e-9 * v["k_pc"]


def test_K_equals_eq8_plus_vf(t, full):
    """Full K = eq. (8) K_c (Table II, 3 planets) + Hessian of the printed V_f."""
    expected = paper_mesh_matrix(K_SP, K_RP) + hessian_of_vf(shaft_values(t, "stiffness"))
    close(full.K, expected)


def test_C_equals_eq12_plus_shaft_damping(t, full):
    """Full C minus the preset's shaft dampings (on V_f's body pairs) = eq. (12) per set.

    The paper's C (eq. 11, zero blocks O_8x8 and O_4x4) has no shaft damping at all.
    """
    shaft_part = hessian_of_vf(shaft_values(t, "damping"))
    close(full.C - shaft_part, paper_mesh_matrix(C_SP, C_RP))


def test_M_is_diagonal_table_II(full):
    """M = diag(I_s, 3 I_p, I_pc - 3 I_p, I_r) per set (README item 1, eq. 3)."""
    diag = [
        x for p in SETS.values() for x in (p["Is"], 3 * p["Ip"], p["Ipc"] - 3 * p["Ip"], p["Ir"])
    ]
    close(full.M, np.diag(diag))


def test_M_is_eq4_in_absolute_coordinates(full):
    """Eq. (4)'s M (planet rotation relative to the carrier) = Sᵀ M S, q_p,abs = q_p,rel + q_c."""
    S = np.eye(16)
    I4 = []
    for j, p in enumerate(SETS.values()):
        S[4 * j + 1, 4 * j + 2] = 1.0
        Is, Ip, Ipc, Ir = p["Is"], p["Ip"], p["Ipc"], p["Ir"]
        I4.append([[Is, 0, 0, 0], [0, 3 * Ip, 3 * Ip, 0], [0, 3 * Ip, Ipc, 0], [0, 0, 0, Ir]])
    eq4 = np.zeros((16, 16))
    for j, blk in enumerate(I4):
        eq4[4 * j : 4 * j + 4, 4 * j : 4 * j + 4] = blk
    close(S.T @ full.M @ S, eq4)


def test_R_rows_are_eq6(full):
    """full.R = eq. (6) R, mesh rows in the order δ_su1, δ_ru1, δ_su2, …, δ_ro2."""
    close(full.R, paper_R())


def test_mesh_stiffness_is_RT_diag_3k_R(t, full):
    """K - K_f = Rᵀ diag(3k) R with eq. (6)'s R, which also equals eq. (8)'s k1..k9."""
    R = paper_R()
    W = np.diag([3 * K_SP, 3 * K_RP] * 4)
    K_mesh = full.K - hessian_of_vf(shaft_values(t, "stiffness"))
    close(K_mesh, R.T @ W @ R)
    close(R.T @ W @ R, paper_mesh_matrix(K_SP, K_RP))

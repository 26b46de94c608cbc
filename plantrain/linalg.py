"""Small linear-algebra helpers: floating null spaces, exact rational elimination, and
symmetric-definite eigenproblems solved to relative accuracy whatever their scales.

Tooth counts are integers, so the rigid-view constraints of a transmission given by its
teeth are integer rows; eliminating them in fractions gives ratios such as 108/23 exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.linalg

from ._jit import njit


def null_space(A: np.ndarray, n: int, rtol: float = 1e-10) -> np.ndarray:
    """Orthonormal basis (columns) of the null space of an m×n matrix (m may be 0)."""
    if A.size == 0:
        return np.eye(n)
    scale = max(1.0, float(np.abs(A).max()))
    return scipy.linalg.null_space(A / scale, rcond=rtol)


def rank(A: np.ndarray, rtol: float = 1e-10) -> int:
    if A.size == 0:
        return 0
    s = np.linalg.svd(A, compute_uv=False)
    return int((s > rtol * max(s[0], 1e-300)).sum())


# ------------------------------------------------- symmetric-definite problems, any scales


def jacobi_svd(F: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F = U·diag(σ)·Vᵀ with σ ascending, U (rows of F × columns) and V orthonormal columns.

    LAPACK's dgejsv with full pivoting (JOBA='F': QR with row and column pivoting, then
    one-sided Jacobi; Drmač and Veselić, SIAM J. Matrix Anal. Appl. 29, 2008). Where
    F = D1·B·D2 with B well conditioned and D1, D2 diagonal of any spread, every σ_i comes with
    a relative error of order ε·κ(B): the scales cost nothing. A bidiagonalising SVD, or eigh
    on FᵀF, errs by ε·σ_max in every σ_i instead, which wipes out every σ_i below ε·σ_max. Rows
    are padded with zeros when F has fewer rows than columns. Raises LinAlgError if Jacobi does
    not converge.
    """
    m, n = F.shape
    if n == 0:
        return np.zeros(0), np.zeros((m, 0)), np.zeros((0, 0))
    if m == 0 or not np.any(F):
        return np.zeros(n), np.zeros((m, n)), np.eye(n)
    A = np.zeros((max(m, n), n), order="F")
    A[:m] = F
    sva, u, v, work, _, info = scipy.linalg.lapack.dgejsv(A, joba=2, jobu=0, jobv=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"one-sided Jacobi SVD did not converge (dgejsv info={info})")
    s = sva * (work[0] / work[1])  # dgejsv returns σ scaled by work[1]/work[0] against overflow
    order = np.argsort(s, kind="stable")
    return s[order], u[:m, order], v[:, order]


def psd_factor(K: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    """B (rank × n) with BᵀB = K, K symmetric positive semidefinite.

    Cholesky with complete pivoting (dpstrf) of K scaled to unit diagonal, stopped at the first
    pivot below ``rtol``. The test runs on the equilibrated matrix, so neither K's units nor any
    diagonal congruence D·K·D (a mass scaling among them) moves the rank it finds.
    """
    n = K.shape[0]
    d = np.diag(K).astype(float)
    live = np.flatnonzero(d > 0)
    if live.size == 0:
        return np.zeros((0, n))
    s = 1.0 / np.sqrt(d[live])
    Ks = s[:, None] * K[np.ix_(live, live)] * s[None, :]
    c, piv, r, info = scipy.linalg.lapack.dpstrf(Ks, tol=rtol)
    if info < 0:
        raise np.linalg.LinAlgError(f"pivoted Cholesky failed (dpstrf info={info})")
    R = np.triu(c)[:r]
    B = np.zeros((r, n))
    B[:, live[piv - 1]] = R
    B[:, live] /= s[None, :]
    return B


@dataclass(frozen=True)
class DefiniteModes:
    """Modes of K·φ = ω²·diag(mass)·φ, K = FᵀF, all n of them, lowest first.

    ``shapes`` are mass-normalised (φᵀ·M·φ = I); the ``rigid`` lowest have ω = 0 exactly.
    ``deflections`` holds, for every elastic mode, the factor's rows F·φ/ω: a unit column whose
    squares are the mode's strain-energy shares per row (NaN for the rigid columns).
    """

    omega: np.ndarray
    shapes: np.ndarray
    deflections: np.ndarray
    rigid: int
    warnings: tuple[str, ...] = ()


def definite_modes(mass: np.ndarray, factor: np.ndarray, rigid: int) -> DefiniteModes:
    """Natural frequencies and shapes of K·φ = ω²·diag(mass)·φ from a factor of K = FᵀF.

    With y = M^½·φ the problem is the SVD of F·M^-½: ω_i = σ_i, y_i = v_i, and F·φ_i/ω_i = u_i.
    That matrix is the factor's columns scaled by 1/√m, exactly the form :func:`jacobi_svd`
    solves to relative accuracy, so an inertia of 1e-30 beside ones of 1e30 costs no digits
    of any frequency (eigh on M^-½·K·M^-½ would keep ω² only to ε·ω_max²). ``rigid`` (how
    many modes have ω = 0, known from the structure) marks the lowest σ as rigid-body modes;
    no tolerance on σ is needed. If Jacobi fails, ``eigh`` on the scaled matrix stands in, with
    a warning.
    """
    mass = np.asarray(mass, dtype=float)
    n = len(mass)
    rigid = min(max(int(rigid), 0), n)
    root = np.sqrt(mass)
    F = factor / root[None, :]
    if not np.all(np.isfinite(F)):
        raise ValueError("the stiffness scaled by the inertias overflows double precision")
    notes: list[str] = []
    try:
        sigma, U, V = jacobi_svd(F)
    except np.linalg.LinAlgError as exc:
        notes.append(
            f"{exc}; frequencies from eigh on M^-1/2·K·M^-1/2 instead, accurate only to "
            "about 1e-16 of the highest ω² each"
        )
        w2, V = np.linalg.eigh(F.T @ F)
        sigma = np.sqrt(np.clip(w2, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            U = (F @ V) / sigma[None, :]
    sigma = sigma.copy()
    sigma[:rigid] = 0.0
    U = U.copy()
    U[:, :rigid] = np.nan
    return DefiniteModes(
        omega=sigma, shapes=V / root[:, None], deflections=U, rigid=rigid, warnings=tuple(notes)
    )


def generalized_modes(K: np.ndarray, mass: np.ndarray, rtol: float = 1e-12) -> DefiniteModes:
    """:func:`definite_modes` for a stiffness matrix given as such: its factor and rank from
    :func:`psd_factor`, so the rigid-body count is n − rank(K) by a scale-free test."""
    B = psd_factor(np.asarray(K, dtype=float), rtol)
    return definite_modes(mass, B, K.shape[0] - B.shape[0])


def exact_null_space(rows: list[list[Fraction]], n: int) -> list[list[Fraction]]:
    """Null-space basis vectors of a rational matrix, by reduced row echelon form."""
    m = [list(r) for r in rows]
    pivots: list[int] = []
    r = 0
    for c in range(n):
        p = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        inv = 1 / m[r][c]
        m[r] = [x * inv for x in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r])]
        pivots.append(c)
        r += 1
        if r == len(m):
            break
    free = [c for c in range(n) if c not in pivots]
    basis = []
    for fcol in free:
        v = [Fraction(0)] * n
        v[fcol] = Fraction(1)
        for i, pc in enumerate(pivots):
            v[pc] = -m[i][fcol]
        basis.append(v)
    return basis


# Padé coefficients b_0 … b_m of degrees 3, 5, 7, 9 and 13 with the bounds θ_m on the power
# norms up to which each is exact in double precision (Higham, "The scaling and squaring
# method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 2005, Table 2.3).
_B3 = np.array((120.0, 60.0, 12.0, 1.0))
_B5 = np.array((30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0))
_B7 = np.array((17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0))
_B9 = np.array((17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                2162160.0, 110880.0, 3960.0, 90.0, 1.0))  # fmt: skip
_B13 = np.array((
    64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
    129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
    40840800.0, 960960.0, 16380.0, 182.0, 1.0,
))  # fmt: skip
_THETA3, _THETA5, _THETA7, _THETA9, _THETA13 = (
    1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1, 2.097847961257068e0,
    5.371920351148152,
)  # fmt: skip


def expm(A: np.ndarray) -> np.ndarray:
    """Matrix exponential by Padé approximation with scaling and squaring (see
    :func:`expm_minus_identity`)."""
    return np.eye(A.shape[0]) + expm_minus_identity(np.ascontiguousarray(A, dtype=float))


@njit(cache=True)
def _power_norm(P: np.ndarray, k: int) -> float:
    return np.max(np.sum(np.abs(P), axis=0)) ** (1.0 / k)


@njit(cache=True)
def _pade_odd_even(A, powers, b):
    """U = A·Σ b_{2k+1} A^{2k}, V = Σ b_{2k} A^{2k} over the even powers given."""
    U = np.zeros_like(A)
    V = np.zeros_like(A)
    for k in range(len(powers)):
        U += b[2 * k + 1] * powers[k]
        V += b[2 * k] * powers[k]
    return A @ U, V


@njit(cache=True)
def expm_minus_identity(A: np.ndarray) -> np.ndarray:
    """exp(A) − I, accurate to working precision in its own magnitude even where exp(A) is
    close to I; by Padé approximation with scaling and squaring (compiled: the simulation
    needs one per linear system it meets).

    A short step's exponential is I + E with E small: stored as I + E it keeps only the
    digits of E that survive next to 1, and every squaring doubles that rounding. Here the
    Padé quotient gives E = (V − U)⁻¹·2U directly and the squarings run on E itself,
    E ← 2E + E², so E keeps its relative precision however small the step (the simulation
    builds its bisection steps, down to 10⁻¹⁰ s, this way).

    The degree and the scaling follow the norms of powers of A, ‖A^k‖^(1/k) (Al-Mohy and
    Higham, "A new scaling and squaring algorithm for the matrix exponential", 2009,
    Algorithm 5.1), not ‖A‖: the step matrices here are badly scaled, where ‖A‖ would call
    for higher degrees and more squarings and lose digits to them. The shortest steps take
    degree 5, not 13. The algorithm's correction ℓ(A, m) for strongly non-normal A (extra
    squarings) is left out; against 50-digit references, for norms 1e-8 to 1e3 on normal,
    non-normal and badly scaled matrices, the relative error stays below 4e-13.
    """
    n = A.shape[0]
    eye = np.eye(n)
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A2 @ A4
    d6 = _power_norm(A6, 6)
    eta = max(_power_norm(A4, 4), d6)
    s = 0
    if eta <= _THETA3:
        U, V = _pade_odd_even(A, (eye, A2), _B3)
    elif eta <= _THETA5:
        U, V = _pade_odd_even(A, (eye, A2, A4), _B5)
    else:
        A8 = A4 @ A4
        d8 = _power_norm(A8, 8)
        eta = max(d6, d8)
        if eta <= _THETA7:
            U, V = _pade_odd_even(A, (eye, A2, A4, A6), _B7)
        elif eta <= _THETA9:
            U, V = _pade_odd_even(A, (eye, A2, A4, A6, A8), _B9)
        else:
            eta = min(eta, max(d8, _power_norm(A4 @ A6, 10)))
            s = max(0, int(np.ceil(np.log2(eta / _THETA13))))
            f = 2.0**-s
            A, A2, A4, A6 = A * f, A2 * f**2, A4 * f**4, A6 * f**6
            b = _B13
            U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4
                     + b[3] * A2 + b[1] * eye)  # fmt: skip
            V = (A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4
                 + b[2] * A2 + b[0] * eye)  # fmt: skip
    E = np.ascontiguousarray(np.linalg.solve(V - U, 2.0 * U))
    for _ in range(s):
        E = 2.0 * E + E @ E
    return E

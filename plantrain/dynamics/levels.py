"""The step matrices and energy rows of every bisection level (numba).

For M_r·q̈ + C·q̇ + K·q = u with u linear over a step: one exponential at the finest step
h/2^L, then doubling up to h, in balanced variables and on Φ − I so that nothing rounds
(docs/simulation.md, "Integration"); the energy rows (the damping form and the mean angle
over a step) alongside, from Taylor series or Van Loan's exponential at the finest step.
"""

from __future__ import annotations

import numpy as np

from ._jit import njit
from .expm import expm_minus_identity


@njit(cache=True)
def _balance(K, minv):
    """ω_s = √max(K_ii/m_i) (at least 1): the scale of the balanced variables (ω_s·θ, θ̇)."""
    w = 1.0
    for i in range(minv.size):
        w = max(w, K[i, i] * minv[i])
    return np.sqrt(w)


@njit(cache=True)
def levels(K, C, minv, tau, count):
    """The step matrices and the energy rows of every bisection level, for ẍ-form
    M_r·q̈ + C·q̇ + K·q = u with u linear over the step.

    steps[k] = [Φ | Γa | Γb] of a step 2^(count−k)·τ (Γa, Γb weigh u at the two ends). One
    exponential at the finest step τ of the augmented matrix [[A, B, 0], [0, 0, I/τ],
    [0, 0, 0]]·τ, then doubling: two steps of τ are one of 2τ with Φ₂ = Φ²,
    Γa₂ = ΦΓa + (ΦΓb + Γa)/2, Γb₂ = Γb + (ΦΓb + Γa)/2. The angles run to hundreds of
    radians while the mesh deflections that matter are 10⁻⁷ rad, so the doubling must not
    round: it runs on E = Φ − I (E₂ = 2E + E²), Φ being I to within 10⁻⁵ at the finest
    steps, and in balanced variables (ω_s·θ, θ̇) with ω_s = √max(K_ii/m_i), where the four
    blocks are of one size; in (θ, θ̇) they span 10¹⁰, and rounding in the stiffness entries
    would swamp the angle entries.

    forms[k] (4n × 3n), for the same step from w = (q̇, q̈, Δu) (Δu = u1 − u0): rows
    0..3n−1 the form M with ∫q̇ᵀCq̇ dt = wᵀMw, rows 3n..4n−1 the mean of q − q(start) over
    the step. Over a step the derivatives x̃ = (q̇, q̈) obey the same system as (q, q̇),
    forced by the constant u̇ = Δu/τ: y = (x̃, u̇) follows ẏ = F·y with the step's own
    propagator P = [[Φ, Γa + Γb], [0, I]], and the damping is ∫yᵀQy dt with Q = C on the q̇
    block. Angles and the constant forcing, which run to hundreds of radians and of kN·m
    and would cancel in a form on (q, q̇, u), do not enter. The finest level's form and
    rows come from ``_finest_energy``; then doubling: M₂ = M + PᵀMP, Δq₂ = Δq + Δq·P,
    ∫₂ = ∫ + τ·Δq + ∫·P (Δq the change of q over the step, ∫ its integral).
    """
    n = minv.size
    m = 2 * n
    w = _balance(K, minv)
    Z = _augmented(K, C, minv, tau, w)
    E = expm_minus_identity(Z)
    e = np.ascontiguousarray(E[:m, :m])
    g1 = np.ascontiguousarray(E[:m, m : m + n])
    gb = np.ascontiguousarray(E[:m, m + n :])
    ga = g1 - gb
    # the energy system in balanced variables y = (ω_s·q̇, q̈, u̇): the step's, times τ
    F = np.zeros((3 * n, 3 * n))
    F[:m, :m] = Z[:m, :m]
    F[:m, m:] = Z[:m, m : m + n]
    Q = np.zeros((3 * n, 3 * n))
    for i in range(n):
        for j in range(n):
            Q[i, j] = C[i, j] / (w * w) * tau
    M, D, R = _finest_energy(F, Q, tau, n)
    steps = np.zeros((count + 1, m, 2 * m))
    forms = np.zeros((count + 1, 4 * n, 3 * n))
    P = np.eye(3 * n)
    span = tau
    for k in range(count, -1, -1):
        steps[k, :, :m] = e
        steps[k, :, m : m + n] = ga
        steps[k, :, m + n :] = gb
        _unbalanced_forms(forms[k], M, R, w, span, n)
        if k == 0:
            break
        for i in range(m):  # this level's propagator of y
            for j in range(m):
                P[i, j] = e[i, j] + (1.0 if i == j else 0.0)
            for j in range(n):
                P[i, m + j] = ga[i, j] + gb[i, j]
        RD = np.vstack((R, D)) @ P
        R = R + span * D + RD[:n]
        D = D + RD[n:]
        M = M + P.T @ (M @ P)
        M = 0.5 * (M + M.T)
        mid = (e @ gb + gb + ga) / 2
        ga = e @ ga + ga + mid
        gb = gb + mid
        e = 2 * e + e @ e
        span *= 2.0
    for k in range(count + 1):  # back from the balanced variables, and Φ = I + E
        for i in range(m):
            for j in range(2 * m):
                if i < n:
                    steps[k, i, j] /= w
                if j < n:
                    steps[k, i, j] *= w
            steps[k, i, i] += 1.0
    return steps, forms


@njit(cache=True)
def _augmented(K, C, minv, tau, w):
    """[[A, B, 0], [0, 0, I/τ], [0, 0, 0]]·τ in balanced variables (ω_s·q, q̇): the matrix
    whose exponential holds Φ − I and the weights of forcing linear over a step τ."""
    n = minv.size
    Z = np.zeros((4 * n, 4 * n))
    for i in range(n):
        Z[i, n + i] = w * tau
        Z[n + i, 2 * n + i] = minv[i] * tau
        Z[2 * n + i, 3 * n + i] = 1.0
        for j in range(n):
            Z[n + i, j] = -minv[i] * K[i, j] * tau / w
            Z[n + i, n + j] = -minv[i] * C[i, j] * tau
    return Z


@njit(cache=True)
def _unbalanced_forms(out, M, R, w, span, n):
    """A level's energy rows in w = (q̇, q̈, Δu) from the balanced ones: ω_s on the q̇
    columns, 1/span on the Δu columns."""
    for j in range(3 * n):
        c = w if j < n else (1.0 / span if j >= 2 * n else 1.0)
        for i in range(3 * n):
            r = w if i < n else (1.0 / span if i >= 2 * n else 1.0)
            out[i, j] = M[i, j] * r * c
        for i in range(n):
            out[3 * n + i, j] = R[i, j] * c / (w * span)


@njit(cache=True)
def _finest_energy(F, Q, tau, n):
    """At the finest step (F, Q already times τ): the damping form M = ∫₀¹ e^{Fᵀs}·Q·e^{Fs} ds
    and, for the v rows S = [I 0 0] of y, D = τ∫₀¹ S·e^{Fs} ds and R = τ²∫₀¹ (1 − s)·S·e^{Fs} ds
    (ω_s times the change of q over the step and its integral).

    A short step (‖F‖₁ ≤ 0.1, the usual finest step) sums their Taylor series to rounding:
    M = Σ T_k/(k+1)! with T_0 = Q, T_k = T_{k−1}F + (T_{k−1}F)ᵀ (each term symmetric, one
    product), D = τ·Σ S·F^k/(k+1)!, R = τ²·Σ S·F^k/(k+2)!. A longer one takes Van Loan's
    exponential of [[−Fᵀ, Q], [0, F]] (M = e^Fᵀ·its upper right block) and one of F with two
    integrators of q̇ appended."""
    N = 3 * n
    norm = 0.0
    for j in range(N):
        norm = max(norm, np.sum(np.abs(F[:, j])))
    if norm <= 0.1:
        M = Q.copy()
        T = Q.copy()
        S = np.zeros((n, N))
        for i in range(n):
            S[i, i] = 1.0
        D = S.copy()
        R = 0.5 * S
        c = 1.0  # 1/(k+1)!
        scale = max(np.max(np.abs(Q)), 1e-300)
        for k in range(1, 40):
            c /= k + 1
            TF = T @ F
            T = TF + TF.T
            S = S @ F
            M += c * T
            D += c * S
            R += c / (k + 2) * S
            if np.max(np.abs(T)) * c <= 1e-18 * scale and np.max(np.abs(S)) * c <= 1e-18:
                break
        return 0.5 * (M + M.T), tau * D, tau * tau * R
    # the form is linear in Q: scaled to F's size, so that neither block rounds the other
    qmax = np.max(np.abs(Q))
    sigma = np.max(np.abs(F)) / qmax if qmax > 0 else 1.0
    V = np.zeros((2 * N, 2 * N))
    V[:N, :N] = -F.T
    V[:N, N:] = sigma * Q
    V[N:, N:] = F
    EV = expm_minus_identity(V)
    EP = np.ascontiguousarray(EV[N:, N:])  # e^F − I
    X12 = np.ascontiguousarray(EV[:N, N:])
    M = (X12 + EP.T @ X12) / sigma
    G = np.zeros((5 * n, 5 * n))  # (ω_s·ρ, ω_s·η, y): η̇ = q̇, ρ̇ = η
    G[2 * n :, 2 * n :] = F
    for i in range(n):
        G[i, n + i] = tau
        G[n + i, 2 * n + i] = tau
    EG = expm_minus_identity(G)
    R = np.ascontiguousarray(EG[:n, 2 * n :])
    D = np.ascontiguousarray(EG[n : 2 * n, 2 * n :])
    return 0.5 * (M + M.T), D, R

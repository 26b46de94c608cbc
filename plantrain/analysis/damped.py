"""Damped modes in undamped modal coordinates: the roots of (λ²I + λĈ + Ω²)η = 0 and the
damping ratio of each elastic mode.

The roots come from one standard eigensolve of the first-order form, each polished by
Rayleigh-quotient iteration on the quadratic; where polishing moves a root (the solve lost
digits to scales many decades apart) they are found again decade by decade by shift and
invert. The distinct roots go to the modes, two each, by an optimal assignment on their modal
energy shares; a mode left without a valid pair gets NaN and a warning, never an error
(docs/modal.md, "Damped modes").
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg
from scipy.optimize import linear_sum_assignment

_EPS = np.finfo(float).eps
_SAME = 1e-8  # two roots closer than this (relative) are one root, unless their vectors differ

Root = tuple[complex, np.ndarray]  # λ and its vector in modal coordinates η (unit length)


def _polish(
    lam: complex, x: np.ndarray, Chat: np.ndarray, w2: np.ndarray, steps: int = 12
) -> tuple[complex, np.ndarray, bool]:
    """Rayleigh-quotient iteration on Q(λ) = λ²I + λĈ + Ω² (modal coordinates).

    Q is complex symmetric, so xᵀQ(λ)x = 0, a quadratic in λ, is the two-sided Rayleigh
    functional: its root nearest λ, after an inverse-iteration step on x, converges cubically
    to a simple root. Each solve works at the root's own scale, so a root far below the largest
    entries of Q keeps its digits. Returns (λ, x, converged).
    """
    n = len(w2)
    lam, x = complex(lam), x.astype(complex) / np.linalg.norm(x)
    step = np.inf
    for _ in range(steps):
        Q = lam * lam * np.eye(n) + lam * Chat + np.diag(w2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            lu, piv = scipy.linalg.lu_factor(Q, check_finite=False)
        if np.any(np.diag(lu) == 0):
            return lam, x, True  # Q(λ) singular: λ is a root to working precision
        y = scipy.linalg.lu_solve((lu, piv), x, check_finite=False)
        top = np.abs(y).max()
        if not np.isfinite(top) or top == 0:
            return lam, x, False
        y = y / top
        x = y / np.linalg.norm(y)
        a, b, c = x @ x, x @ (Chat @ x), x @ (w2 * x)
        if a == 0:
            return lam, x, False
        d = np.sqrt(b * b - 4 * a * c)
        q = -(b + d) / 2 if abs(b + d) >= abs(b - d) else -(b - d) / 2
        cands = [q / a, c / q] if q != 0 else [0j]
        new = complex(min(cands, key=lambda z: abs(z - lam)))
        step = abs(new - lam)
        lam = new
        if step <= 4 * _EPS * abs(new):
            return lam, x, True
    return lam, x, step <= 1e-12 * abs(lam)  # stalled at round-off is converged too


def _from_eig(w: np.ndarray, Chat: np.ndarray, rigid: int) -> tuple[list[Root], bool]:
    """Every root at once from the modal first-order form, each polished.

    State (ω_i·η_i for the elastic modes, η̇ for all): A = [[0, Ω], [−Ω, −Ĉ]], a standard
    eigenproblem with well-balanced entries (no generalized QZ, no M). Returns the polished
    roots with Im λ ≥ 0, and whether every one converged within 1e-6 of where the eigensolve
    put it (if not, the solve lost digits to graded scales and the caller looks further).
    """
    n = len(w)
    r = n - rigid
    e = np.arange(rigid, n)
    A = np.zeros((r + n, r + n))
    A[np.arange(r), r + e] = w[e]
    A[r + e, np.arange(r)] = -w[e]
    A[r:, r:] = -Chat
    lam, X = scipy.linalg.eig(A, check_finite=False)
    if not np.all(np.isfinite(lam)):
        return [], False
    w2 = w**2
    out, good = [], True
    for k in range(len(lam)):
        if lam[k].imag < 0:
            continue
        x = X[r:, k] / np.linalg.norm(X[r:, k])  # η̇ = λη: the direction of η
        new, _, ok = _polish(lam[k], x, Chat, w2)
        good &= ok and abs(new - lam[k]) <= 1e-6 * abs(lam[k])
        if ok:
            out.append((new, x))  # the solver's vector: a repeated root keeps its whole space
    return out, good


def _from_bands(w: np.ndarray, Chat: np.ndarray, rigid: int) -> list[Root]:
    """The roots decade by decade, by shift and invert on the quadratic.

    For a shift σ = −s, λ = σ + 1/ν turns Q(λ) = 0 into ν²I + ν·Q(σ)⁻¹Q'(σ) + Q(σ)⁻¹ = 0,
    whose companion matrix has entries of the size of 1/|λ − σ| for the roots near σ: those
    come out of a standard eigensolve with the digits a graded all-at-once solve loses. Each
    decade s = 10^k between the scales the modes suggest (ω_i, Ĉ_ii, ω_i²/Ĉ_ii, one decade
    either side; a root far outside them, e.g. an undamped rigid-body root at 0, is not
    sought) keeps the roots with s/√10 ≤ |λ| < s·√10, each then polished. A root that
    polishing carries away by more than 1e-3 is kept as the band gave it, and a vector that
    polishing turns away from the eigensolver's stays the eigensolver's, so a repeated root
    keeps as many independent vectors as it has.
    """
    n = len(w)
    w2 = w**2
    c = np.diag(Chat)
    scales = np.concatenate([w, c, w2 / np.where(c > 0, c, np.inf)])
    scales = scales[(scales > 0) & np.isfinite(scales)]
    if scales.size == 0:
        return []
    lo, hi = np.floor(np.log10(scales.min())) - 1, np.ceil(np.log10(scales.max())) + 1
    out: list[Root] = []
    for k in np.arange(lo, hi + 1):
        s = 10.0**k
        sigma = -s * 1.0137  # off the round numbers a root might sit on
        Q = sigma * sigma * np.eye(n) + sigma * Chat + np.diag(w2)
        d = np.sqrt(np.abs(np.diag(Q)))
        S = 1.0 / np.where(d > 0, d, 1.0)  # equilibrated: Q⁻¹ = S·(S·Q·S)⁻¹·S
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            lu = scipy.linalg.lu_factor(S[:, None] * Q * S[None, :], check_finite=False)
            Qi = S[:, None] * scipy.linalg.lu_solve(lu, np.diag(S), check_finite=False)
        if not np.all(np.isfinite(Qi)):
            continue
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Qi, -Qi @ (2 * sigma * np.eye(n) + Chat)]])
        nu, X = scipy.linalg.eig(A, check_finite=False)
        for j in np.flatnonzero(np.isfinite(nu) & (nu != 0)):
            lam = sigma + 1.0 / nu[j]
            if lam.imag < 0 or not s / 10**0.5 <= abs(lam) < s * 10**0.5:
                continue
            x = X[:n, j] / np.linalg.norm(X[:n, j])
            new, y, ok = _polish(lam, x, Chat, w2)
            if ok and abs(new - lam) <= 1e-3 * abs(lam):
                lam = new
                if abs(np.vdot(x, y)) >= 0.9:  # not turned inside a repeated root's space
                    x = y
            out.append((complex(lam), x))
    return out


def _pool(found: list[Root]) -> list[Root]:
    """The distinct roots among ``found``, conjugates added: a root equal to one kept (within
    1e-8) counts again only if its vector is independent of theirs (a repeated root, e.g. the
    planet modes of individual planets); nearly real roots are made real."""
    kept: list[Root] = []
    for lam, x in found:
        if abs(lam.imag) <= 1e-12 * abs(lam):
            k = np.argmax(np.abs(x))
            x = (x * (abs(x[k]) / x[k])).real
            lam, x = complex(lam.real), x / np.linalg.norm(x)
        if lam.real > 1e-9 * abs(lam):
            continue  # C, K ⪰ 0: no root grows; this one did not converge to a true root
        for cand in ((lam, x), (lam.conjugate(), x.conj())) if lam.imag else ((lam, x),):
            same = [v for mu, v in kept if abs(mu - cand[0]) <= _SAME * max(abs(mu), abs(cand[0]))]
            if same:
                Q = np.linalg.qr(np.array(same).T)[0]
                if np.linalg.norm(cand[1] - Q @ (Q.conj().T @ cand[1])) < 1e-3:
                    continue
            kept.append(cand)
    return kept


def _clusters(w: np.ndarray) -> list[list[int]]:
    """Runs of (nearly) equal ω (relative 1e-6): the modes of a degenerate frequency, whose
    shapes are any basis of their common space, so no root belongs to one of them alone."""
    out: list[list[int]] = []
    for i in range(len(w)):
        if out and abs(w[i] - w[out[-1][-1]]) <= 1e-6 * w[i]:
            out[-1].append(i)
        else:
            out.append([i])
    return out


def _assign(roots: list[Root], w: np.ndarray, rigid: int) -> list[tuple[complex, complex] | None]:
    """Two roots to every elastic mode, None where no valid pair is left.

    Roots go to groups of equal frequency (:func:`_clusters`; one slot per rigid-body mode,
    two per elastic one) by an optimal assignment on each root's modal energy share,
    (ω_i² + |λ|²)·|η_i|², summed over the group; conjugates are regrouped; inside a group the
    conjugate pairs are pairs and the real roots pair largest with smallest (an overdamped
    mode's fast and slow roots), and the pairs go to the group's modes by their shares again.
    A pair whose ω = √(λ1·λ2) (or |λ|) is not within a factor 10 of its mode's is refused.
    """
    n = len(w)
    pairs: list[tuple[complex, complex] | None] = [None] * (n - rigid)
    if not roots:
        return pairs
    lam = np.array([mu for mu, _ in roots])
    eta = np.array([x for _, x in roots]).T  # modes × roots
    share = (w[:, None] ** 2 + np.abs(lam)[None, :] ** 2) * np.abs(eta) ** 2
    share /= np.maximum(share.sum(axis=0, keepdims=True), 1e-300)
    groups = _clusters(w)
    cap = [len(g) * (1 if g[0] < rigid else 2) for g in groups]
    owner = [gi for gi, c in enumerate(cap) for _ in range(c)]
    gshare = np.array([share[g].sum(axis=0) for g in groups])
    slots, cols = linear_sum_assignment(-np.log(np.maximum(gshare[owner], 1e-300)))
    held: list[list[int]] = [[] for _ in groups]
    for sl, k in zip(slots, cols):
        held[owner[sl]].append(int(k))
    partner = _conjugate_partners(lam)
    _regroup_conjugates(held, partner, len(lam))
    for g, ks in zip(groups, held):
        if g[0] < rigid:
            continue
        units = [(k, partner[k]) for k in ks if lam[k].imag > 0 and partner.get(k) in ks]
        real = sorted((k for k in ks if lam[k].imag == 0), key=lambda k: abs(lam[k]))
        while len(real) >= 2:
            units.append((real.pop(), real.pop(0)))
        if not units:
            continue
        cost = np.array(
            [[-np.log(max(share[i, a] + share[i, b], 1e-300)) for a, b in units] for i in g]
        )
        for ri, ui in zip(*linear_sum_assignment(cost)):
            i = g[ri]
            l1, l2 = (complex(lam[k]) for k in units[ui])
            wp = np.sqrt(abs(l1 * l2))
            if w[i] / 10 <= wp <= 10 * w[i]:
                pairs[i - rigid] = (l1, l2)
    return pairs


def _conjugate_partners(lam: np.ndarray) -> dict[int, int]:
    """Root index -> the index of its exact conjugate, both ways."""
    partner: dict[int, int] = {}
    for k in range(len(lam)):
        if lam[k].imag > 0:
            j = next(
                (j for j in range(len(lam)) if j not in partner and lam[j] == lam[k].conjugate()),
                None,
            )
            if j is not None:
                partner[k], partner[j] = j, k
    return partner


def _regroup_conjugates(held: list[list[int]], partner: dict[int, int], n_roots: int) -> None:
    """Swap roots between the groups ``held`` (in place) until no conjugate pair is split
    across two groups, where a root of the other group can take the partner's place."""
    where = {k: gi for gi, ks in enumerate(held) for k in ks}
    for _ in range(n_roots + 1):  # each swap completes one conjugate pair inside a group
        bad = [
            (gi, k)
            for gi, ks in enumerate(held)
            for k in ks
            if k in partner and partner[k] in where and where[partner[k]] != gi
        ]
        if not bad:
            break
        gi, k = bad[0]
        p = partner[k]
        x = next(
            (j for j in held[gi] if j != k and (j not in partner or where.get(partner[j]) != gi)),
            None,
        )
        if x is None:
            break
        gj = where[p]
        held[gj][held[gj].index(p)] = x
        held[gi][held[gi].index(x)] = p
        where[x], where[p] = gj, gi


def _pair_values(pair: tuple[complex, complex]) -> tuple[float, float]:
    """(damped frequency, damping ratio) of one mode's two roots.

    A conjugate pair gives ω = |λ|, ζ = −Re λ/|λ|; two real roots (overdamped) ω² = λ1·λ2,
    ζ = −(λ1 + λ2)/(2ω)."""
    l1, l2 = pair
    if l1.imag != 0:
        up = l1 if l1.imag > 0 else l2
        return abs(up.imag), -up.real / abs(up)
    w2 = l1.real * l2.real
    if not w2 > 0:
        return np.nan, np.nan
    w = float(np.sqrt(w2))
    return 0.0, -(l1.real + l2.real) / (2 * w)


def damped_modes(
    w: np.ndarray, Chat: np.ndarray, rigid: int
) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Damped frequency and damping ratio of each elastic mode, from modal coordinates with
    ``rigid`` rigid-body modes first (ω = 0), and warnings for those that cannot be given.

    The roots of the all-at-once eigensolve, polished, serve alone when every one of them held
    still under polishing; otherwise those found decade by decade replace them. The distinct
    roots are then assigned to the modes (two each) by participation.
    """
    r = len(w) - rigid
    notes: list[str] = []
    try:
        found, good = _from_eig(w, Chat, rigid)
        if not good:
            found = _from_bands(w, Chat, rigid)
        pairs = _assign(_pool(found), w, rigid)
    except (np.linalg.LinAlgError, ValueError) as exc:
        notes.append(f"damped eigenproblem failed ({exc}); damping ratios not given")
        return np.full(r, np.nan), np.full(r, np.nan), notes
    wd, zeta = np.full(r, np.nan), np.full(r, np.nan)
    for i, pair in enumerate(pairs):
        if pair is not None:
            wd[i], zeta[i] = _pair_values(pair)
    # Ĉ ⪰ 0, so a zero diagonal entry means an undamped mode: exactly 0, and no round-off
    # "−0.0000" elsewhere (a small positive ζ is kept: light damping of a stiff mode is real)
    zeta[(np.diag(Chat)[rigid:] == 0) | ((zeta < 0) & (zeta > -1e-12))] = 0.0
    lost = [str(i + 1) for i in range(r) if not np.isfinite(zeta[i])]
    if lost:
        notes.append(
            f"damped mode(s) {', '.join(lost)}: the roots of (λ²M + λC + K)φ = 0 could not be "
            "paired with these undamped modes; their damping ratios are not given"
        )
    return wd, zeta, notes


__all__ = ["damped_modes"]

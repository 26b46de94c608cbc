"""The compiled inner loop of the simulation (numba).

Between events the reduced system is linear with fixed matrices, so one step is
x ← Φ·x + Γa·u_k + Γb·u_{k+1} (the exact solution for forcing linear over the step). The
loop also watches for the events that end a linear stretch: a mesh entering or leaving its
backlash band, a slipping friction element whose slip changes sign, a locked one whose
torque exceeds its capacity. It stops before the step that crosses one, so the caller can
locate the event by bisection.

The energy terms of a step are integrated as exactly as the state: the damping by a
quadratic form, the work of forcing linear over the step from the mean angle over it, both
with the same propagator as the state (``levels``). A step whose state is not finite
ends the call (status 3).
"""

from __future__ import annotations

import numpy as np

from ._jit import njit
from .expm import expm_minus_identity


@njit(cache=True)
def region(delta: np.ndarray, band: np.ndarray, out: np.ndarray) -> None:
    """Contact pattern of backlash meshes: +1 / −1 beyond ±b, 0 inside the dead band."""
    for j in range(delta.size):
        if delta[j] > band[j]:
            out[j] = 1
        elif delta[j] < -band[j]:
            out[j] = -1
        else:
            out[j] = 0


@njit(cache=True, fastmath=True)
def _step(x, steps, k, lev, u0, u1, z, out):
    """One step of level ``lev`` with system ``k`` of the bank: out = [Φ Γa Γb]·[x u0 u1]
    (one contiguous row product each)."""
    m = x.size
    nu = u0.size
    for i in range(m):
        z[i] = x[i]
    for i in range(nu):
        z[m + i] = u0[i]
        z[m + nu + i] = u1[i]
    for i in range(m):
        s = 0.0
        for j in range(z.size):
            s += steps[k, lev, i, j] * z[j]
        out[i] = s


@njit(cache=True)
def _nonfinite(x):
    """Index of the first entry of x that is not finite, −1 if there is none."""
    for i in range(x.size):
        if not abs(x[i]) <= 1.7976931348623157e308:  # false for inf and nan
            return i
    return -1


@njit(cache=True)
def _event(xn, n, rb, rb0, band, pattern, sr, ssign, lm, lu1, lcap1, l_drag, dv, now, delta):
    """True when state xn is past an event of the stretch that started in ``pattern``."""
    nb = rb.shape[0]
    for j in range(nb):
        s = rb0[j]
        for i in range(n):
            s += rb[j, i] * xn[i]
        delta[j] = s
    region(delta, band, now)
    for j in range(nb):
        if now[j] != pattern[j]:
            return True
    for j in range(sr.shape[0]):
        rel = 0.0
        for i in range(n):
            rel += sr[j, i] * xn[n + i]
        if ssign[j] * rel < 0.0:
            return True
    for j in range(lm.shape[0]):
        lam = lu1[j]
        for k in range(dv.size):
            lam += l_drag[j, k] * dv[k]
        for i in range(2 * n):
            lam += lm[j, i] * xn[i]
        if abs(lam) > lcap1[j]:
            return True
    return False


@njit(cache=True)
def _drags(x, n, drag_idx, drag_cc, dv):
    """The aerodynamic drag torques −c·ω·|ω| on the coordinates that have drag, at state x
    (held over the step that starts there)."""
    for k in range(drag_idx.size):
        w = x[n + drag_idx[k]]
        dv[k] = -drag_cc[k] * w * abs(w)


@njit(cache=True)
def _add_drags(drag_idx, dv, u0, u1):
    for k in range(drag_idx.size):
        u0[drag_idx[k]] += dv[k]
        u1[drag_idx[k]] += dv[k]


@njit(cache=True)
def _interp(A, p, out):
    """Row p (fractional) of a sample array, linear between rows."""
    k = int(p)
    if k >= A.shape[0] - 1:
        k = A.shape[0] - 2
    f = p - k
    for i in range(A.shape[1]):
        out[i] = A[k, i] + f * (A[k + 1, i] - A[k, i])


@njit(cache=True)
def _code(pattern):
    c = 0
    w = 1
    for j in range(pattern.size):
        c += (pattern[j] + 1) * w
        w *= 3
    return c


@njit(cache=True)
def _mesh_ends(j, x, xn, n, rb, rb0):
    """Deflection and its rate of backlash mesh j at the two ends of a step (x, xn)."""
    da = rb0[j]
    db = rb0[j]
    va = 0.0
    vb = 0.0
    for i in range(n):
        da += rb[j, i] * x[i]
        db += rb[j, i] * xn[i]
        va += rb[j, i] * x[n + i]
        vb += rb[j, i] * xn[n + i]
    return da, db, va, vb


@njit(cache=True)
def _hermite(s, da, ma, db, mb):
    """The cubic through values da, db and slopes ma, mb (per unit s) at s = 0 and 1."""
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    return h00 * da + h10 * ma + h01 * db + h11 * mb


@njit(cache=True)
def _turning_points(da, ma, db, mb):
    """The extrema s of the Hermite cubic through (0, da, ma) and (1, db, mb): the roots of
    its derivative a s² + b s + c (per unit s), NaN where there is none."""
    a = 6.0 * (da - db) + 3.0 * (ma + mb)
    b = -6.0 * (da - db) - 4.0 * ma - 2.0 * mb
    c = ma
    r0 = r1 = np.nan
    if abs(a) > 1e-300:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            root = np.sqrt(disc)
            r0 = (-b + root) / (2.0 * a)
            r1 = (-b - root) / (2.0 * a)
    elif abs(b) > 1e-300:
        r0 = -c / b
    return r0, r1


@njit(cache=True)
def _brief_contact(x, xn, n, rb, rb0, band, pattern, tau):
    """A free mesh (pattern 0 at both ends) that touched within the step: the cubic through
    δ and δ' at the step's ends leaves the dead band between them."""
    for j in range(rb.shape[0]):
        if pattern[j] != 0:
            continue
        da, db, va, vb = _mesh_ends(j, x, xn, n, rb, rb0)
        # Hermite cubic δ(s), s in [0, 1]: δ' = a s² + b s + c (per unit s)
        ma, mb = va * tau, vb * tau
        if max(abs(da), abs(db)) + (4.0 / 27.0) * (abs(ma) + abs(mb)) <= band[j]:
            continue  # |h00|, |h01| ≤ 1 summing to 1 and |h10|, |h11| ≤ 4/27: it cannot leave
        r0, r1 = _turning_points(da, ma, db, mb)
        for r in (r0, r1):
            if 0.0 < r < 1.0 and abs(_hermite(r, da, ma, db, mb)) > band[j]:
                return True
    return False


@njit(cache=True)
def _separation_level(x, n, rb, rb0, band, pattern, ddot, h, lev, top):
    """The first level from ``lev`` (at most ``top``) whose step cannot take a mesh to the
    edge of its backlash band, out of contact or into it: its margin to the edge exceeds
    what its speed and (last step's) acceleration cover in the step, |v|·τ + |a|·τ²/2."""
    for j in range(rb.shape[0]):
        d = rb0[j]
        v = 0.0
        for i in range(n):
            d += rb[j, i] * x[i]
            v += rb[j, i] * x[n + i]
        margin = pattern[j] * d - band[j] if pattern[j] != 0 else band[j] - abs(d)
        while lev < top:
            tau = h / (1 << lev)
            if margin >= abs(v) * tau + 0.5 * abs(ddot[j]) * tau * tau:
                break
            lev += 1
    return lev


@njit(cache=True)
def _slip_rates(x, u, n, sr, kc, minv, qdd, out_v, out_a):
    """Slip speeds and slip accelerations of the slipping elements at state x (forcing u):
    q̈ = M⁻¹(u − [K C]·x) of the stretch's linear system. ``qdd`` receives q̈."""
    for i in range(n):
        f = u[i]
        for j in range(2 * n):
            f -= kc[i, j] * x[j]
        qdd[i] = minv[i] * f
    for j in range(sr.shape[0]):
        v = 0.0
        a = 0.0
        for i in range(n):
            v += sr[j, i] * x[n + i]
            a += sr[j, i] * qdd[i]
        out_v[j] = v
        out_a[j] = a


@njit(cache=True)
def _slip_level(x, n, sr, ssign, kc, minv, qdd, sv, sa, h, lev, top):
    """The first level from ``lev`` (at most ``top``) whose step cannot take a slipping
    element's slip speed to zero: its margin exceeds what its slip acceleration and jerk
    (q⃛ = −M⁻¹[K C]·(q̇, q̈), the forcing's rate left out) cover in the step,
    |a|·τ + |j|·τ²/2. For one mode of rate ω plus a mean, at ω·τ ≥ 2 this is at least twice
    the oscillation's amplitude, so a step it lets through does not reverse the slip."""
    for j in range(sr.shape[0]):
        margin = ssign[j] * sv[j]
        jerk = 0.0
        for i in range(n):
            if sr[j, i] == 0.0:
                continue
            f = 0.0
            for k in range(n):
                f -= kc[i, k] * x[n + k] + kc[i, n + k] * qdd[k]
            jerk += sr[j, i] * minv[i] * f
        while lev < top:
            tau = h / (1 << lev)
            if margin >= abs(sa[j]) * tau + 0.5 * abs(jerk) * tau * tau:
                break
            lev += 1
    return lev


@njit(cache=True)
def _slip_reverses(sv0, sa0, sv1, sa1, ssign, tau):
    """A slipping element whose slip speed, as the cubic through its values and rates at the
    step's ends, changes sign within the step (the ends alone may not show it)."""
    for j in range(ssign.size):
        da = ssign[j] * sv0[j]
        db = ssign[j] * sv1[j]
        ma = ssign[j] * sa0[j] * tau
        mb = ssign[j] * sa1[j] * tau
        if min(da, db) - (4.0 / 27.0) * (abs(ma) + abs(mb)) > 0.0:
            continue
        r0, r1 = _turning_points(da, ma, db, mb)
        for r in (r0, r1):
            if 0.0 < r < 1.0 and _hermite(r, da, ma, db, mb) < 0.0:
                return True
    return False


@njit(cache=True)
def _rhs(y, frac, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0, out):
    """ẏ of the reduced system in contact pattern ``pattern``, forcing at fraction ``frac``
    of the step (linear between u0 and u1, drag included and held): the same model the step
    matrices integrate, written out for the split of an event step. y = (q, q̇, ∫(q − q0)dt,
    ∫ damping power dt): the last n + 1 entries integrate the energy terms along."""
    power = 0.0
    for i in range(n):
        f = u0[i] + frac * (u1[i] - u0[i]) + c0[i]
        d = 0.0
        for j in range(n):
            f -= kr[i, j] * y[j] + cr[i, j] * y[n + j]
            d += cr[i, j] * y[n + j]
        out[n + i] = f
        out[i] = y[n + i]
        out[2 * n + i] = y[i] - q0[i]
        power += d * y[n + i]
    for j in range(rb.shape[0]):
        if pattern[j] == 0:
            continue
        dl = rb0[j]
        vl = 0.0
        for i in range(n):
            dl += rb[j, i] * y[i]
            vl += rb[j, i] * y[n + i]
        force = kb[j] * (dl - pattern[j] * band[j]) + cb[j] * vl
        power += cb[j] * vl * vl
        for i in range(n):
            out[n + i] -= rb[j, i] * force
    for i in range(n):
        out[n + i] *= minv[i]
    out[3 * n] = power


@njit(cache=True)
def _rk4(y, a, b, tau, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0,
         work):  # fmt: skip
    """y advanced in place over fractions [a, b] of a step of length tau, by classical RK4:
    the event steps are so short (ω·τ ≲ 10⁻²) that one RK4 step is exact to rounding."""
    k1, k2, k3, k4, z = work[0], work[1], work[2], work[3], work[4]
    m = y.size
    dt = (b - a) * tau
    _rhs(y, a, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0, k1)
    for i in range(m):
        z[i] = y[i] + 0.5 * dt * k1[i]
    c = 0.5 * (a + b)
    _rhs(z, c, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0, k2)
    for i in range(m):
        z[i] = y[i] + 0.5 * dt * k2[i]
    _rhs(z, c, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0, k3)
    for i in range(m):
        z[i] = y[i] + dt * k3[i]
    _rhs(z, b, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb, band, pattern, q0, k4)
    for i in range(m):
        y[i] += dt * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0


@njit(cache=True)
def _crossings(x, xn, n, rb, rb0, band, old, new, tau, r):
    """For each mesh that changed region over the step, the fraction of the step where it
    meets its band edge, from the Hermite cubic through δ and δ' at the step's ends (Newton
    from the linear guess); 2 for the others. Returns how many changed (0: a slip or lock
    event)."""
    count = 0
    for j in range(rb.shape[0]):
        r[j] = 2.0
        if new[j] == old[j]:
            continue
        count += 1
        edge = (new[j] if old[j] == 0 else old[j]) * band[j]
        da, db, va, vb = _mesh_ends(j, x, xn, n, rb, rb0)
        ma, mb = va * tau, vb * tau
        s = (edge - da) / (db - da) if db != da else 0.5
        s = min(max(s, 0.0), 1.0)
        for _ in range(4):
            g = _hermite(s, da, ma, db, mb) - edge
            dg = (
                (6 * s**2 - 6 * s) * (da - db)
                + (3 * s**2 - 4 * s + 1) * ma
                + (3 * s**2 - 2 * s) * mb
            )
            if dg == 0.0:
                break
            s = min(max(s - g / dg, 0.0), 1.0)
        r[j] = s
    return count


@njit(cache=True)
def run(
    x, P, P_end, n, s,
    codes, steps, uconst, lms, lconst, forms, kcs,
    U, lu, lcap, usrc, scap,
    rb, rb0, band, pattern,
    sr, ssign, smask, drag_idx, drag_cc, l_drag, h,
    rec_every, rec_offset, rec_x, rec_p, acc, contact_levels,
    kr, cr, c0, minv, kb, cb, rate, ddot, counts, check_start, fault,
):  # fmt: skip
    """Advance from position P to P_end, in units of h/2^L from the first sample.

    ``s`` indexes the bank of step matrices of this topology, one per backlash contact
    pattern (``codes``); level l is a step of h/2^l. Each step is the largest one that does
    not pass the next output time (so every output sample is an exact state); a step that
    crosses an event is retried at half the length, which bisects it down to h/2^L, and
    after an event the steps are whole again at once (the run keeps no grid of h). A change
    of contact pattern whose system is in the bank is taken here; anything else is returned
    to the caller with x just past it.

    Returns (status, position, bank index, records): status 0 at P_end, 1 for a slip or lock
    event, 2 for a contact pattern not in the bank (``pattern`` then holds it), 3 for a step
    whose state or energy terms are not finite (x is left at the last finite state, the
    position is the end of that step, ``fault[0]`` the index in x of the first entry that is
    not finite; −1 for an energy term, x then being the step's finite end). States are recorded where (rec_offset + P) is a
    multiple of rec_every; ``counts`` accumulates the steps tried and the contact changes.
    ``ddot`` carries the mesh deflection accelerations of the last step from call to call;
    ``rate`` is the fastest mode (every mesh in contact), to size the RK4 pieces of an event
    step. With ``check_start`` the state at P is first checked for a slip or lock (the call
    after a new contact pattern was banked). Near a possible separation of a mesh in contact
    (faster than a step of h may show) the step is halved, down to h/2^contact_levels.

    ``acc`` accumulates [source work, damping, clutch slip, drag, body friction], each
    integrated over the step as the step integrates the state (``_book``); ``smask`` is 1
    for a slipping clutch or brake, 0 for a body's friction. The drag torques of the
    coordinates ``drag_idx`` (coefficients ``drag_cc``) are held over each step; ``l_drag``
    weighs them into the torques of the locked elements.
    """
    nb = rb.shape[0]
    nl = lconst.shape[1]
    levels = steps.shape[1] - 1
    z = np.empty(steps.shape[3])
    unit = 1 << levels
    now = np.empty(nb, dtype=np.int64)
    delta = np.empty(nb)
    nrec = 0
    xn = np.empty_like(x)
    nu = U.shape[1]
    u0 = np.empty(nu)
    u1 = np.empty(nu)
    l1 = np.empty(nl)
    c1 = np.empty(nl)
    us0 = np.empty(nu)  # source torques at the two ends of a step
    us1 = np.empty(nu)
    sc0 = np.empty(scap.shape[1])  # slip capacities at the two ends of a step
    sc1 = np.empty(scap.shape[1])
    dv = np.empty(drag_idx.size)
    wk = np.empty(3 * n)  # (q̇, q̈, Δu) at a step's start: its energy terms follow
    dq = np.empty(n)  # the mean over an event step of q − q(start)
    nsr = sr.shape[0]
    qdd = np.empty(n)  # q̈ at the step's start and (qdd1) at its end
    qdd1 = np.empty(n)
    start_ok = False  # sv0, sa0, qdd hold the slip rates at x
    sv0 = np.empty(nsr)  # slip speeds and accelerations at a step's two ends
    sa0 = np.empty(nsr)
    sv1 = np.empty(nsr)
    sa1 = np.empty(nsr)

    p = P / unit
    _interp(usrc, p, us0)
    _interp(scap, p, sc0)
    if check_start:
        _drags(x, n, drag_idx, drag_cc, dv)
        _locks(lu, lcap, lconst[s], p, l1, c1)
        if _event(x, n, rb, rb0, band, pattern, sr, ssign, lms[s], l1, c1, l_drag, dv, now,
                  delta):  # fmt: skip
            return 1, P, s, 0
    uc, lm, lc, kc = uconst[s], lms[s], lconst[s], kcs[s]  # this pattern's rows, sliced once
    floor = 0
    hunting = False
    hunt_end = 0
    y = np.empty(3 * n + 1)  # an event step's state with its energy integrals
    work = np.empty((5, 3 * n + 1))  # RK4 stages for the split of event steps
    cross = np.empty(nb)  # where in an event step each mesh changes region
    cur = np.empty(nb, dtype=np.int64)  # the contact pattern along it
    next_rec = P + rec_every - (rec_offset + P) % rec_every  # the next output time
    while P < P_end:
        lev = floor
        target = min(P_end, next_rec)
        while lev < levels and P + (1 << (levels - lev)) > target:
            lev += 1
        if lev < contact_levels:
            lev = _separation_level(x, n, rb, rb0, band, pattern, ddot, h, lev, contact_levels)
        p = P / unit
        counts[0] += 1
        _drags(x, n, drag_idx, drag_cc, dv)
        slips = nsr > 0 and lev < levels
        end_ok = False
        if slips:  # a slip that may reverse within the step: a shorter step
            if not start_ok:
                _forcing(U, uc, p, 0.0, u0, u1)
                _add_drags(drag_idx, dv, u0, u1)
                _slip_rates(x, u0, n, sr, kc, minv, qdd, sv0, sa0)
                start_ok = True
            if lev < contact_levels:
                lev = _slip_level(x, n, sr, ssign, kc, minv, qdd, sv0, sa0, h, lev,
                                  contact_levels)  # fmt: skip
        span_units = 1 << (levels - lev)
        span = span_units / unit
        _forcing(U, uc, p, span, u0, u1)
        _add_drags(drag_idx, dv, u0, u1)
        _step(x, steps, s, lev, u0, u1, z, xn)
        bad = _nonfinite(xn)
        if bad >= 0:
            fault[0] = bad
            return 3, P + span_units, s, nrec
        _locks(lu, lcap, lc, p + span, l1, c1)
        crossed = _event(xn, n, rb, rb0, band, pattern, sr, ssign, lm, l1, c1, l_drag, dv,
                         now, delta)  # fmt: skip
        if not crossed and lev < levels:
            crossed = _brief_contact(x, xn, n, rb, rb0, band, pattern, span * h)
        if not crossed and slips:
            _slip_rates(xn, u1, n, sr, kc, minv, qdd1, sv1, sa1)
            crossed = _slip_reverses(sv0, sa0, sv1, sa1, ssign, span * h)
            end_ok = not crossed
        if crossed and lev < levels:
            floor = lev + 1  # retry from the same point with half the step
            hunting = True
            hunt_end = P + span_units  # the event lies in [P, hunt_end]
            continue
        _interp(usrc, p + span, us1)
        _interp(scap, p + span, sc1)
        # the finest step holds a contact change: redo it exactly, the old pattern up to
        # the crossing and the new one after it (several meshes in turn), so the event
        # time is not rounded to the step (the mesh damping force jumps there)
        split = crossed and _crossings(x, xn, n, rb, rb0, band, pattern, now, span * h, cross) > 0
        if split:
            counts[1] += 1
            _interp(U, p, u0)
            _interp(U, p + span, u1)
            _add_drags(drag_idx, dv, u0, u1)
            for i in range(2 * n):
                y[i] = x[i]
            for i in range(2 * n, 3 * n + 1):
                y[i] = 0.0
            for j in range(nb):
                cur[j] = pattern[j]
            a = 0.0
            while True:  # each changed mesh switches at its own crossing, in order
                j = np.argmin(cross)
                b = min(cross[j], 1.0)
                # RK4 pieces with ω·τ ≤ 0.02: local error (ω·τ)⁵/120 ≈ 3e-11 relative; the
                # damping integrated along with the mesh damping of each piece's pattern
                pieces = max(1, int(np.ceil(rate * (b - a) * span * h / 0.02)))
                for k in range(pieces):
                    a_k = a + (b - a) * k / pieces
                    b_k = a + (b - a) * (k + 1) / pieces
                    _rk4(y, a_k, b_k, span * h, u0, u1, n, kr, cr, c0, minv, rb, rb0, kb, cb,
                         band, cur, x, work)  # fmt: skip
                if cross[j] > 1.0:
                    break
                cur[j] = now[j]
                cross[j] = 2.0
                a = b
            for i in range(2 * n):
                xn[i] = y[i]
            bad = _nonfinite(xn)
            if bad >= 0:
                fault[0] = bad
                return 3, P + span_units, s, nrec
            for i in range(n):
                dq[i] = y[2 * n + i] / (span * h)
            acc[1] += y[3 * n]
            _work(x, xn, dq, n, us0, us1, sc0, sc1, sr, ssign, smask, drag_idx, dv, acc)
        else:
            _book(x, xn, u0, u1, n, forms, s, lev, kc, minv, us0, us1, sc0, sc1, sr, ssign,
                  smask, drag_idx, dv, wk, acc)  # fmt: skip
        if not abs(acc[0] + acc[1] + acc[2] + acc[3] + acc[4]) <= 1.7976931348623157e308:
            fault[0] = -1
            for i in range(2 * n):  # finite, and it shows what overflowed
                x[i] = xn[i]
            return 3, P + span_units, s, nrec
        for i in range(nu):
            us0[i] = us1[i]
        for i in range(sc0.size):
            sc0[i] = sc1[i]
        for j in range(nb):
            va = 0.0
            vb = 0.0
            for i in range(n):
                va += rb[j, i] * x[n + i]
                vb += rb[j, i] * xn[n + i]
            ddot[j] = (vb - va) / (span * h)
        for i in range(2 * n):
            x[i] = xn[i]
        P += span_units
        # the end's slip rates are the next step's start's, unless drag (evaluated afresh
        # at each start) changes the forcing there
        start_ok = end_ok and drag_idx.size == 0
        if start_ok:
            for j in range(nsr):
                sv0[j] = sv1[j]
                sa0[j] = sa1[j]
            for i in range(n):
                qdd[i] = qdd1[i]
        # hunting an event: when this step, the first half of the rest of the step that
        # crossed, did not cross, the other half does: go straight to its first half. (It
        # may not, after a touch too brief for the finest step: the hunt then ends with it.)
        hunting = hunting and not crossed and hunt_end - P == span_units
        floor = min(lev + 1, levels) if hunting else 0
        if P == next_rec:
            next_rec += rec_every
            for i in range(2 * n):
                rec_x[nrec, i] = x[i]
            rec_p[nrec] = P / unit
            nrec += 1
        if not crossed:
            continue
        # the finest step crossed an event: the new contact pattern's system, if banked,
        # then a slip or a lock goes back to the caller
        for j in range(nb):
            pattern[j] = now[j]
        code = _code(pattern)
        found = -1
        for j in range(codes.size):
            if codes[j] == code:
                found = j
                break
        if found < 0:
            return 2, P, s, nrec
        s = found
        uc, lm, lc, kc = uconst[s], lms[s], lconst[s], kcs[s]  # this pattern's rows, once
        _locks(lu, lcap, lc, P / unit, l1, c1)
        _drags(x, n, drag_idx, drag_cc, dv)
        if _event(x, n, rb, rb0, band, pattern, sr, ssign, lm, l1, c1, l_drag, dv, now, delta):
            return 1, P, s, nrec
    return 0, P, s, nrec


@njit(cache=True)
def _forcing(U, uconst, p, span, u0, u1):
    """Forcing at the two ends of a step of ``span`` samples from position p."""
    _interp(U, p, u0)
    _interp(U, p + span, u1)
    for i in range(u0.size):
        u0[i] += uconst[i]
        u1[i] += uconst[i]


@njit(cache=True)
def _locks(lu, lcap, lconst, p, l1, c1):
    if l1.size == 0:
        return
    _interp(lu, p, l1)
    _interp(lcap, p, c1)
    for i in range(l1.size):
        l1[i] += lconst[i]


@njit(cache=True, fastmath={"reassoc", "contract"})
def _book(x, xn, u0, u1, n, forms, s, lev, kc, minv, us0, us1, sc0, sc1, sr, ssign, smask,
          drag_idx, dv, wk, acc):  # fmt: skip
    """The energy terms of a step x → xn of the linear system (forcing u0 → u1, drag held),
    exact for it: the damping ∫q̇ᵀCq̇ dt as a quadratic form, and the mean of q − q(start)
    over the step (which the work of forcing linear in time needs), as rows, both in
    w = (q̇, q̈, u1 − u0) at the step's start (``levels``). The form is symmetric, and
    most of Δu is zero (forcing that does not change over the step): its rows and columns
    are summed only where it is not."""
    for i in range(n):
        wk[i] = x[n + i]
        f = u0[i]
        for j in range(2 * n):
            f -= kc[i, j] * x[j]
        wk[n + i] = minv[i] * f
        wk[2 * n + i] = u1[i] - u0[i]
    e = 0.0
    for i in range(2 * n):  # the (q̇, q̈) block
        r = 0.0
        for j in range(2 * n):
            r += forms[s, lev, i, j] * wk[j]
        e += wk[i] * r
    for i in range(2 * n, 3 * n):  # the rows of the Δu that are not zero, both halves
        if wk[i] == 0.0:
            continue
        r = 0.0
        for j in range(2 * n):
            r += forms[s, lev, i, j] * wk[j]
        rr = 0.0
        for j in range(2 * n, 3 * n):
            rr += forms[s, lev, i, j] * wk[j]
        e += wk[i] * (2.0 * r + rr)
    acc[1] += e
    # the work of the torques that change over the step needs the mean of q − q(start):
    # on a source's coordinate, on those of a slipping element whose capacity ramps
    src = 0.0
    for i in range(n):
        src += us1[i] * (xn[i] - x[i])
        if us1[i] != us0[i]:
            src -= (us1[i] - us0[i]) * _mean_angle(forms, s, lev, n, i, wk)
    acc[0] += src
    for j in range(sr.shape[0]):
        turned = 0.0
        for i in range(n):
            turned += sr[j, i] * (xn[i] - x[i])
        loss = sc1[j] * turned
        if sc1[j] != sc0[j]:
            mean = 0.0
            for i in range(n):
                if sr[j, i] != 0.0:
                    mean += sr[j, i] * _mean_angle(forms, s, lev, n, i, wk)
            loss -= (sc1[j] - sc0[j]) * mean
        loss *= ssign[j]
        acc[2] += smask[j] * loss
        acc[4] += (1.0 - smask[j]) * loss
    for k in range(drag_idx.size):
        acc[3] -= dv[k] * (xn[drag_idx[k]] - x[drag_idx[k]])


@njit(cache=True, fastmath={"reassoc", "contract"})
def _mean_angle(forms, s, lev, n, i, wk):
    """The mean over the step of q_i − q_i(start), from the step's w."""
    r = 0.0
    for j in range(3 * n):
        r += forms[s, lev, 3 * n + i, j] * wk[j]
    return r


@njit(cache=True, fastmath={"reassoc", "contract"})
def _work(x, xn, dq, n, us0, us1, sc0, sc1, sr, ssign, smask, drag_idx, dv, acc):
    """Source work, slip losses and drag loss of a step x → xn: for a torque f linear over
    the step, ∫f·q̇ dt = f1·Δq − (f1 − f0)·mean(q − q0) (by parts; ``dq`` holds the mean
    where f changes); the drag torques are held over the step."""
    src = 0.0
    for i in range(n):
        src += us1[i] * (xn[i] - x[i]) - (us1[i] - us0[i]) * dq[i]
    acc[0] += src
    for j in range(sr.shape[0]):
        turned = 0.0
        mean = 0.0
        for i in range(n):
            turned += sr[j, i] * (xn[i] - x[i])
            mean += sr[j, i] * dq[i]
        loss = ssign[j] * (sc1[j] * turned - (sc1[j] - sc0[j]) * mean)
        acc[2] += smask[j] * loss
        acc[4] += (1.0 - smask[j]) * loss
    for k in range(drag_idx.size):
        acc[3] -= dv[k] * (xn[drag_idx[k]] - x[drag_idx[k]])


@njit(cache=True)
def _balance(K, minv):
    """ω_s = √max(K_ii/m_i) (at least 1): the scale of the balanced variables (ω_s·θ, θ̇)."""
    w = 1.0
    for i in range(minv.size):
        w = max(w, K[i, i] * minv[i])
    return np.sqrt(w)


@njit(cache=True)
def step_levels(K, C, minv, tau, count):
    """Step matrices of every bisection level, out[k] = [Φ | Γa | Γb] of a step
    2^(count−k)·τ (``levels``)."""
    return levels(K, C, minv, tau, count)[0]


@njit(cache=True)
def energy_levels(K, C, minv, tau, count):
    """The energy rows of every bisection level (``levels``)."""
    return levels(K, C, minv, tau, count)[1]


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
    Z = np.zeros((4 * n, 4 * n))
    for i in range(n):
        Z[i, n + i] = w * tau
        Z[n + i, 2 * n + i] = minv[i] * tau
        Z[2 * n + i, 3 * n + i] = 1.0
        for j in range(n):
            Z[n + i, j] = -minv[i] * K[i, j] * tau / w
            Z[n + i, n + j] = -minv[i] * C[i, j] * tau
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
        # back to w = (q̇, q̈, Δu): ω_s on the q̇ columns, 1/span on the Δu columns
        for j in range(3 * n):
            c = w if j < n else (1.0 / span if j >= 2 * n else 1.0)
            for i in range(3 * n):
                r = w if i < n else (1.0 / span if i >= 2 * n else 1.0)
                forms[k, i, j] = M[i, j] * r * c
            for i in range(n):
                forms[k, 3 * n + i, j] = R[i, j] * c / (w * span)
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

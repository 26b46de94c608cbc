"""The paper's Section IV run (configs/paper_section4.yaml) through plantrain, checked against
the independent solve_ivp integrator (plantrain.dynamics.reference):

(a) the full 25 s run: wall time (median of 5 after a warm-up that loads numba), steps,
    contact changes, events;
(b) its speed error against a tight-tolerance reference (Radau, rtol 1e-10) over the first
    3 s, with the spread of the reference itself (rtol 1e-8 against 1e-10) to show what
    "tight" buys; with --full also the second gear, 13–25 s, from plantrain's state at 13 s,
    against Radau at rtol 1e-10 and 1e-9 (about 5 minutes more);
(c) the 1 s around the shift, 12.0–13.0 s, from the same state: solve_ivp Radau with the
    analytic Jacobian at rtol 1e-6 against plantrain, wall times (medians of runs taken in
    turns, 3 of Radau and 21 of plantrain) and their ratio;
(d) the file's settings against a run with every accuracy control tighter (step 0.1 ms,
    contact refinement 7, event resolution 14) over the full 25 s.

Speeds sampled inside a gear impact (the tooth contacts of the rattle last ~30 µs and change
a planet's speed by up to 0.2 rad/s) depend on the impact's timing to the microsecond, and
so differ between any two integrators more than the motion does; the speed from the angles
over each output interval (Δθ/Δt, what an encoder reads) does not. Both are printed.

    python benchmarks/bench_shift.py [--full]
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
from _timing import baseline, median_time, report

from plantrain.config.scenario import load_scenario
from plantrain.dynamics.reference import reference_solve
from plantrain.dynamics.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
CHECK_SPAN = (0.0, 3.0)  # (b): the reference from rest over this stretch
WINDOW = (12.0, 13.0)  # (c)
SECOND_GEAR = (13.0, 25.0)  # (b) with --full


def state_at(sc, tr, t0: float):
    """plantrain's own state at t0: the last sample of a run that ends there (exact)."""
    return simulate(sc.model_copy(update={"duration": t0}), tr).snapshot(t0)


def _worst(err: np.ndarray, t: np.ndarray, bodies: list[str]) -> str:
    k, j = np.unravel_index(err.argmax(), err.shape)
    return f"{err.max():.4g} rad/s ({bodies[j]} at t = {t[k]:.3f} s)"


def _compare(label: str, r, ref, span: tuple[float, float], bodies: list[str]) -> None:
    """Speed errors of run ``r`` against ``ref`` over ``span``, relative to the peak speed."""
    sel = (r.t >= span[0] - 1e-9) & (r.t <= span[1] + 1e-9)
    err = np.abs(r.omega[sel] - ref.omega)
    peak = float(np.abs(ref.omega).max())
    per_sample = err.max(axis=1) / peak
    dt = np.diff(ref.t)[:, None]
    enc = np.abs(np.diff(r.theta[sel], axis=0) / dt - np.diff(ref.theta, axis=0) / dt)
    print(
        f"{label}: max {err.max() / peak:.2e} of peak |ω| {peak:.4g} rad/s, "
        f"{_worst(err, ref.t, bodies)}; 99th percentile {np.quantile(per_sample, 0.99):.2e}, "
        f"99.9th {np.quantile(per_sample, 0.999):.2e}, "
        f"median {np.median(per_sample):.1e}; {(per_sample > 1e-3).sum()} of {len(ref.t)} "
        f"samples over 1e-3; speeds from angles (Δθ/Δt): max {enc.max() / peak:.2e}"
    )


def main() -> None:
    full = "--full" in sys.argv[1:]
    sc, tr = load_scenario(ROOT / "configs" / "paper_section4.yaml")
    base = baseline()
    print(f"baseline (100 × eigh 16×16): {base * 1e3:.2f} ms")

    # (a) the full run
    runs = []
    wall = median_time(lambda: runs.append(simulate(sc, tr)), repeat=5)
    r = runs[-1]
    report("(a) plantrain, Section IV, 25 s", wall, base, target=0.5)
    kinds = {}
    for _, kind, _ in r.events:
        kinds[kind] = kinds.get(kind, 0) + 1
    st = r.stats
    print(
        f"    step {sc.step:g} s: {st['steps']} steps of it, {st['steps_tried']} steps tried "
        f"(with bisection and refinement), {st['contact_changes']} contact changes, "
        f"events {st['events']} ({', '.join(f'{n} {k}' for k, n in kinds.items())}), "
        f"{st['systems']} linear systems"
    )

    # (b) its error against a tight reference
    refs = {}
    for rtol in (1e-8, 1e-10):
        w0 = time.perf_counter()
        refs[rtol] = reference_solve(sc, tr, CHECK_SPAN, rtol=rtol)
        print(
            f"    reference rtol {rtol:g} over {CHECK_SPAN[0]:g}–{CHECK_SPAN[1]:g} s: "
            f"{time.perf_counter() - w0:.1f} s wall, {refs[rtol].stats['steps']} steps"
        )
    _compare(f"(b) the 25 s run against Radau rtol 1e-10, {CHECK_SPAN[0]:g}–{CHECK_SPAN[1]:g} s",
             r, refs[1e-10], CHECK_SPAN, r.bodies)  # fmt: skip
    _compare("    Radau rtol 1e-8 against 1e-10", refs[1e-8], refs[1e-10], CHECK_SPAN, r.bodies)
    if full:
        # the second gear from plantrain's state at its start: both references from there
        t0, t1 = SECOND_GEAR
        start = state_at(sc, tr, t0)
        own = simulate(sc, tr, t_span=(t0, t1), initial=start)
        second = {}
        for rtol in (1e-9, 1e-10):
            w0 = time.perf_counter()
            second[rtol] = reference_solve(sc, tr, SECOND_GEAR, rtol=rtol, initial=start)
            print(f"    reference rtol {rtol:g} over {t0:g}–{t1:g} s: "
                  f"{time.perf_counter() - w0:.0f} s wall")  # fmt: skip
        _compare(f"(b) plantrain against Radau rtol 1e-10, {t0:g}–{t1:g} s", own, second[1e-10],
                 SECOND_GEAR, r.bodies)  # fmt: skip
        _compare("    Radau rtol 1e-9 against 1e-10", second[1e-9], second[1e-10], SECOND_GEAR,
                 r.bodies)  # fmt: skip

    # (c) the window around the shift from the same state
    t0, t1 = WINDOW
    start = state_at(sc, tr, t0)
    # interleaved, so that both see the same state of this noisy machine: three rounds of
    # one Radau run and seven plantrain runs, after a warm-up of each
    ref = reference_solve(sc, tr, WINDOW, rtol=1e-6, initial=start)
    win = simulate(sc, tr, t_span=WINDOW, initial=start)
    ref_times, pt_times, rounds = [], [], []
    for _ in range(3):
        w0 = time.perf_counter()
        ref = reference_solve(sc, tr, WINDOW, rtol=1e-6, initial=start)
        ref_times.append(time.perf_counter() - w0)
        these = []
        for _ in range(7):
            w0 = time.perf_counter()
            win = simulate(sc, tr, t_span=WINDOW, initial=start)
            these.append(time.perf_counter() - w0)
        pt_times += these
        rounds.append(ref_times[-1] / statistics.median(these))
    t_ref, t_pt = statistics.median(ref_times), statistics.median(pt_times)
    report(f"(c) solve_ivp Radau rtol 1e-6, jac, {t0:g}–{t1:g} s", t_ref, base)
    print(
        f"    {ref.stats['steps']} steps, {ref.stats['phases']} phases, {ref.stats['nfev']} f-evals"
    )
    report(f"(c) plantrain, {t0:g}–{t1:g} s, same state", t_pt, base)
    print(
        f"    {win.stats['steps']} steps, {win.stats['steps_tried']} tried, "
        f"{win.stats['contact_changes']} contact changes, {win.stats['systems']} linear systems"
    )
    err = np.abs(win.omega - ref.omega)
    print(
        f"    Radau / plantrain wall time: {t_ref / t_pt:.1f} (target 100; per round "
        f"{', '.join(f'{q:.0f}' for q in rounds)}); "
        f"max |Δω| between the two: {_worst(err, ref.t, win.bodies)}"
    )

    # (d) the file's settings against tighter ones
    tight = simulate(
        sc.model_copy(update={"step": 1e-4, "contact_refinement": 7, "event_resolution": 14}), tr
    )
    gap = np.abs(r.omega - tight.omega).max(axis=1)
    peak = float(np.abs(tight.omega).max())
    print(
        f"(d) the file's settings against step 1e-4, refinement 7, resolution 14 over 25 s: "
        f"max {gap.max() / peak:.2e} of peak (t = {r.t[gap.argmax()]:.3f} s), "
        f"99.9th percentile {np.quantile(gap, 0.999) / peak:.2e}, median {np.median(gap) / peak:.1e}"
    )


if __name__ == "__main__":
    main()

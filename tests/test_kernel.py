"""The compiled loop (plantrain.dynamics.kernel.run) on a one-body oscillator whose swing just
grazes its backlash band edge: amplitude b·(1 + ε), ε = 1e-10 … 1e-8.

A touch that shallow is over within the finest step. The loop halves a step that shows one
and takes the other half as known to cross; the hunt must end with the step that held the
touch, not run on at the finest step to the end of the call (which made such a run 300×
slower).
"""

from __future__ import annotations

import numpy as np
import pytest

from plantrain.dynamics import kernel as _kernel
from plantrain.dynamics.arrays import (
    COUNT_TRIED,
    N_COUNTS,
    N_ENERGY,
    STATUS_END,
    BankArrays,
    Drags,
    Forcing,
    Linear,
    Meshes,
    Settings,
    Slips,
    Tally,
)
from plantrain.dynamics.levels import levels as build_levels

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)


def _graze(eps: float, phase: float) -> tuple[int, np.ndarray]:
    """Steps tried over 200 steps of h = 1 ms, ω = 100 rad/s, against a 1e8 N/m contact."""
    h, levels, w, b = 1e-3, 10, 100.0, 1e-3
    kr, cr, minv, kb, cb = (
        np.array([[w * w]]),
        np.zeros((1, 1)),
        np.array([1.0]),
        np.array([1e8]),
        np.zeros(1),
    )
    patterns = (0, 1, -1)
    # the rows as the simulation builds them (one call of levels per pattern, as System does)
    rows = [build_levels(kr + (kb[0] if p else 0.0), cr, minv, h / 2**levels, levels)
            for p in patterns]  # fmt: skip
    steps, forms = (np.array([r[k] for r in rows]) for k in (0, 1))
    kcs = np.array([np.hstack([kr + (kb[0] if p else 0.0), cr]) for p in patterns])
    uconst = np.array([[kb[0] * p * b] for p in patterns])
    a = b * (1 + eps)
    x = np.array([a * np.sin(phase), a * w * np.cos(phase)])
    nh = 200
    counts = np.zeros(N_COUNTS, dtype=np.int64)
    status, P, _, _ = _kernel.run(
        x, 0, nh << levels, 0, np.zeros(1, dtype=np.int64), False,
        BankArrays(np.array([p + 1 for p in patterns], dtype=np.int64), steps, uconst,
                   np.zeros((3, 0, 2)), np.zeros((3, 0)), forms, kcs),
        Forcing(np.zeros((nh + 1, 1)), np.zeros((nh + 1, 0)), np.zeros((nh + 1, 0)),
                np.zeros((nh + 1, 1)), np.zeros((nh + 1, 0))),
        Meshes(np.ones((1, 1)), np.zeros(1), np.array([b]), kb, cb),
        Slips(np.zeros((0, 1)), np.zeros(0), np.zeros(0)),
        Drags(np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((0, 0))),
        Linear(kr, cr, np.zeros(1), minv, np.sqrt(w * w + kb[0])),
        Settings(h, 4, (1 << levels) * 10**6, 0),
        Tally(np.zeros((4, 2)), np.zeros(4), np.zeros(N_ENERGY), counts, np.zeros(1),
              np.zeros(1, dtype=np.int64)),
        np.zeros(1),  # lead, given as the simulation gives it (one compiled specialization)
    )  # fmt: skip
    assert status == STATUS_END and P == nh << levels
    return int(counts[COUNT_TRIED]), x


@pytest.mark.parametrize("eps", [1e-10, 1e-9, 1e-8])
@pytest.mark.parametrize("phase", [0.0, 0.3, 0.77])
def test_a_grazing_touch_ends_the_hunt(eps, phase):
    tried, x = _graze(eps, phase)
    # 200 steps of h, about 3 grazes a step of 20 ms·ω/π, each a bisection of 10 levels
    # and the refinement near the edge: some hundreds; an endless hunt is 10⁵
    assert tried < 3000, tried
    # and the swing is kept: the contact is too shallow to take energy (no damping here)
    energy = 0.5 * x[1] ** 2 + 0.5 * 100.0**2 * x[0] ** 2
    assert energy == pytest.approx(0.5 * (100.0 * 1e-3 * (1 + eps)) ** 2, rel=1e-6)

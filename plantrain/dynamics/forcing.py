"""The torques of a stretch of a run: the sources, the slipping friction joints at their
capacity, the capacities of the locked ones, and the torque each locked joint carries."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config.schema import GROUND
from .model import Model
from .switching import Switches
from .systems import System


class Torques(NamedTuple):
    """Over the sample times: every torque on every body (sources and slipping friction),
    the sources alone, the slipping joints' capacities, the locked joints' capacities, and
    which joints slip (the columns of ``slip_cap``)."""

    tau: np.ndarray
    src: np.ndarray
    slip_cap: np.ndarray
    lock_cap: np.ndarray
    slipping: list[str]


def torques(model: Model, sw: Switches, sys: System, times: np.ndarray) -> Torques:
    """The forcing of system ``sys`` at ``times``, with the run's element state ``sw``."""
    src = model.source_torque(times)
    tau = src.copy()
    slipping = sw.slipping()
    scap = np.zeros((len(times), len(slipping)))
    for j, key in enumerate(slipping):
        jt = model.joints[key]
        cap = sw.capacity(key, times)
        scap[:, j] = cap
        s = sw.slip[key]
        tau[:, model.index[jt.a]] -= s * cap
        if jt.b != GROUND:
            tau[:, model.index[jt.b]] += s * cap
    lcap = np.zeros((len(times), len(sys.locked)))
    for j, key in enumerate(sys.locked):
        lcap[:, j] = sw.capacity(key, times)
    return Torques(tau, src, scap, lcap, slipping)


def slip_rows(model: Model, sys: System, slipping: list[str]) -> np.ndarray:
    """Rows that give each slipping joint's slip speed from the reduced speeds."""
    sr = np.zeros((len(slipping), sys.n))
    idx = sys.topo.index
    for j, key in enumerate(slipping):
        jt = model.joints[key]
        if jt.a in idx:
            sr[j, idx[jt.a]] += 1.0
        if jt.b in idx:
            sr[j, idx[jt.b]] -= 1.0
    return sr


def lock_torques(
    model: Model, sw: Switches, sys: System, x: np.ndarray, t: float, theta0: np.ndarray
) -> np.ndarray:
    """The torque each locked joint of ``sys`` carries at state x and time t, with the
    angle offsets θ0 of the merged bodies."""
    tau = torques(model, sw, sys, np.array([t])).tau
    constant = sys.g_full - sys.K_full @ theta0  # g − K·θ0, over bodies
    lam = sys.lock_matrix() @ x + (tau[0] + constant) @ sys.W
    drags = sys.lock_set.drags
    if drags.idx.size:
        w = x[sys.n + drags.idx]
        lam += drags.locks @ (-drags.cc * w * np.abs(w))
    return lam

"""Where a run starts and where it is sampled: the state it starts from (the scenario's own,
or a snapshot of another run) and the output grid, the same for plantrain's integrator and
the independent reference (``reference.py``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from ..analysis.kinematics import analyse_state, rigid_model
from ..config.scenario import Scenario
from .model import Model, Ramp


@dataclass(frozen=True, eq=False)
class Snapshot:
    """The state of a run at time ``t``, to start another run from.

    ``theta`` and ``omega`` are the angles [rad] and speeds [rad/s] of every body, in the
    order of ``SimulationResult.bodies`` (``Model.names``). ``engaged`` holds the elements
    applied at ``t``: the ideal ones engaged, the friction ones commanded on. ``ramps`` the
    apply and release times of the friction elements still acting (applied, or in their
    release ramp); a friction element in ``engaged`` without one acts at full capacity.
    Which friction joints are locked follows from the speeds: a joint whose two sides turn
    at one speed (a body at rest, for its Coulomb friction) locks if it can carry its torque.
    """

    t: float
    theta: np.ndarray
    omega: np.ndarray
    engaged: frozenset[str] = frozenset()
    ramps: Mapping[str, Ramp] = field(default_factory=lambda: MappingProxyType({}))


def initial_speeds(model: Model) -> np.ndarray:
    """The scenario's initial speeds of every body: the input's alone fills the others
    kinematically when ``initial_engaged`` is a drive state; bodies not given are at rest."""
    sc = model.scenario
    omega = np.zeros(len(model.names))
    given = dict(sc.initial_speeds)
    t = model.transmission
    if set(given) == {t.input}:
        r = analyse_state(rigid_model(model.graph), sorted(set(sc.initial_engaged)))
        if r.is_drive and not r.idle:
            for name, mu in r.speeds.items():
                assert mu is not None  # no idle body: every speed follows the input's
                omega[model.index[name]] = mu * given[t.input]
            return omega
    for name, value in given.items():
        omega[model.index[name]] = value
    return omega


def initial_snapshot(model: Model, t0: float = 0.0) -> Snapshot:
    """The scenario's own start at t0: angles 0 (meshes centred in their backlash), its
    initial speeds, its initially engaged elements."""
    return Snapshot(
        t=t0,
        theta=np.zeros(len(model.names)),
        omega=initial_speeds(model),
        engaged=frozenset(model.scenario.initial_engaged),
    )


def output_grid(sc: Scenario, t0: float, t1: float) -> np.ndarray:
    """The output samples of the scenario (every 1/sample_rate from 0) within [t0, t1]."""
    grid = np.arange(0.0, sc.duration + 0.5 / sc.sample_rate, 1.0 / sc.sample_rate)
    grid = grid[grid <= sc.duration + 1e-12]
    return grid[(grid >= t0 - 1e-12) & (grid <= t1 + 1e-12)]


def run_span(
    sc: Scenario, t_span: tuple[float, float] | None, initial: Snapshot | None
) -> tuple[float, float]:
    """The (t0, t1) a run covers: ``t_span``, else from the initial snapshot's time (or 0)
    to the scenario's end. A snapshot must be taken at t0."""
    if t_span is None:
        t0 = initial.t if initial is not None else 0.0
        t_span = (t0, sc.duration)
    t0, t1 = float(t_span[0]), float(t_span[1])
    if not 0.0 <= t0 < t1 <= sc.duration * (1 + 1e-12):
        raise ValueError(
            f"t_span ({t0:g}, {t1:g}) must lie within the scenario's 0–{sc.duration:g} s, "
            "its start before its end"
        )
    if initial is not None and abs(initial.t - t0) > 1e-9 * max(1.0, abs(t0)):
        raise ValueError(f"the initial state is at t = {initial.t:g} s, the run starts at {t0:g}")
    return t0, t1

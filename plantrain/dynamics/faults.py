"""The errors of a run whose numbers overflow (valid inputs, but a model that runs away or
values past double precision): when and where, not a numpy warning and a result of nan."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from .model import Model
from .start import Snapshot, initial_speeds
from .systems import System

HINT = (
    "the model is unstable or its numbers too large for double precision: check the "
    "torques, speeds, stiffnesses and inertias and their units (N·m, rad/s, N/m, kg·m²)"
)


def _bodies(group: tuple[str, ...]) -> str:
    """A coordinate named by its bodies."""
    if len(group) == 1:
        return f"body '{group[0]}'"
    return "bodies " + ", ".join(f"'{b}'" for b in group) + " (locked together)"


def nonfinite(sys: System, x: np.ndarray, t: float, index: int) -> ModelError:
    """The error for a step at time t whose state entry ``index`` (of x, angles then
    speeds) went non-finite; −1: its energy terms, from the fastest coordinate."""
    n = sys.n
    if index < 0 or not n:
        with np.errstate(all="ignore"):
            i = int(np.argmax(np.abs(x[n:]))) if n else 0
        where = (
            f"the energy terms overflow; {_bodies(sys.topo.groups[i])} turns at "
            f"{abs(x[n + i]):.3g} rad/s"
            if n
            else "the energy terms overflow"
        )
    else:
        i = index % n
        where = ("speed of " if index >= n else "angle of ") + _bodies(sys.topo.groups[i])
    return ModelError(f"the run became non-finite at t = {t:.6g} s ({where})\n    hint: {HINT}")


def overflow_before_start(model: Model, t: float, start: Snapshot | None) -> ModelError:
    """The error for an overflow before the first step: it names the fastest initial speed
    (of ``start``, or the scenario's own)."""
    with np.errstate(all="ignore"):
        omega = start.omega if start is not None else initial_speeds(model)
        i = int(np.argmax(np.abs(omega)))
    return ModelError(
        f"the run became non-finite at t = {t:.6g} s, before its first step "
        f"(the fastest: body '{model.names[i]}' at {abs(omega[i]):.3g} rad/s)"
        f"\n    hint: {HINT}"
    )


def matrices_overflow() -> ModelError:
    """The error for a model whose matrices overflow as they are built."""
    return ModelError(
        "the model's matrices are not finite: its inertias, stiffnesses or loads "
        f"overflow double precision\n    hint: {HINT}"
    )

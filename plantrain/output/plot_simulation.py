"""A simulation run drawn: member speeds in rpm, one panel per planetary set (the paper's
Figs. 11-12), shifts marked. Draws into the axes given or a new figure and returns the figure;
saving it, and choosing a backend, is the caller's part."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..config.schema import Transmission
from .plot import figure_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..dynamics.simulate import SimulationResult


def speed_panels(t: Transmission, run: SimulationResult) -> list[tuple[str, list[str]]]:
    """(title, bodies) per panel: each planetary set's members, then the bodies outside the
    sets, when there are any."""
    panels = [(f"set {ps.id}", [*ps.members.values(), ps.carrier]) for ps in t.planetary_sets]
    placed = {b for _, bodies in panels for b in bodies}
    rest = [b for b in run.bodies if b not in placed]
    if rest:
        panels.append(("other bodies", rest))
    return panels


def plot_simulation(
    t: Transmission, run: SimulationResult, ax: Sequence[Axes] | None = None
) -> Figure:
    """Member speeds against time, a panel per entry of :func:`speed_panels` (into ``ax``,
    one axes each, or a new figure of stacked panels), shift instants dotted."""
    panels = speed_panels(t, run)
    made = ax is None
    if ax is None:
        import matplotlib.pyplot as plt

        fig, grid = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True,
                                 squeeze=False)  # fmt: skip
        axes = list(grid[:, 0])
    else:
        axes = list(ax)
        fig = figure_of(axes[0])
    shifts = sorted({ev[0] for ev in run.events if ev[1] in ("engage", "release")})
    rpm = 30.0 / np.pi
    for panel, (title, bodies) in zip(axes, panels):
        for b in dict.fromkeys(bodies):
            if b in run.bodies:
                panel.plot(run.t, run.speed(b) * rpm, lw=0.9, label=b)
        for ts in shifts:
            panel.axvline(ts, color="0.5", ls=":", lw=0.8)
        panel.set_ylabel("speed [rpm]")
        panel.set_title(title, fontsize=9)
        panel.legend(fontsize=7, loc="upper right", ncol=4)
        panel.grid(alpha=0.3)
    axes[len(panels) - 1].set_xlabel("time [s]")
    if made:
        fig.suptitle(t.title, fontsize=10)
        fig.tight_layout()
    return fig

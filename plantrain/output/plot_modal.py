"""Pictures of modal results: mode shapes as bars over the bodies, and the Campbell diagram
of one gear. Each function draws into the axes given or a new figure, and returns the figure;
saving it, and choosing a backend, is the caller's part."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .plot import figure_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..analysis.campbell import Campbell
    from ..analysis.modal import Modes


def plot_mode_shapes(
    m: Modes, title: str | None = None, ax: Sequence[Axes] | None = None
) -> Figure:
    """Each elastic mode's shape over the bodies (scaled to its largest deflection), one
    panel per mode: into ``ax`` (one axes per mode) or a new grid of three columns."""
    n = len(m.omega)
    made = ax is None
    if ax is None:
        import matplotlib.pyplot as plt

        cols = max(1, min(n, 3))  # a state without elastic modes: one empty panel
        rows = max(1, -(-n // cols))
        fig, grid = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.6 * rows), squeeze=False)
        panels = [grid[k // cols][k % cols] for k in range(rows * cols)]
    else:
        panels = list(ax)
        fig = figure_of(panels[0])
    x = np.arange(len(m.bodies))
    for k, panel in enumerate(panels):
        if k >= n:
            panel.set_axis_off()
            continue
        shape = m.body_shapes[:, k]
        shape = shape / np.abs(shape).max()
        panel.bar(x, shape, color=["#d62728" if v < 0 else "#1f77b4" for v in shape])
        panel.set_xticks(x, m.bodies, rotation=90, fontsize=6)
        panel.set_ylim(-1.1, 1.1)
        panel.axhline(0, color="k", lw=0.5)
        panel.set_title(f"mode {k + 1}: {m.frequencies_hz[k]:.1f} Hz", fontsize=8)
    if made:
        engaged = f"engaged: {', '.join(m.engaged) or 'none'}"
        fig.suptitle(engaged if title is None else f"{title}\n{engaged}", fontsize=9)
        fig.tight_layout()
    return fig


def plot_campbell(
    c: Campbell, gear: int = 0, title: str | None = None, ax: Axes | None = None
) -> Figure:
    """The Campbell diagram of ``c.gears[gear]``: each mesh order's harmonics as lines
    against input speed, the elastic frequencies level, the crossings marked; ``title`` (the
    transmission's, say) above the gear's name."""
    g = c.gears[gear]
    lo, hi = c.speed_rpm
    made = ax is None
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(8, 5.5))
    fmax = 0.0
    for o in g.orders:
        for h in range(1, c.harmonics + 1):
            f_hi = h * o.order * hi / 60.0
            fmax = max(fmax, f_hi)
            ax.plot(
                [lo, hi],
                [h * o.order * lo / 60.0, f_hi],
                lw=1.2,
                ls="-" if h == 1 else "--",
                label=f"{o.owner} ×{h} (Z={o.teeth}{'*' if o.derived_teeth else ''})",
            )
    top = fmax * 1.05 if fmax > 0 else max(g.frequencies_hz, default=1.0)
    for k, f in enumerate(g.frequencies_hz):
        if f <= top:
            ax.axhline(f, color="0.6", lw=0.8)
            ax.annotate(f"mode {k + 1}: {f:.0f} Hz", (hi, f), fontsize=7, ha="right", va="bottom")
    ax.scatter(
        [x.speed_rpm for x in g.crossings],
        [x.frequency_hz for x in g.crossings],
        color="#d62728",
        zorder=3,
        s=18,
        label="crossings",
    )
    ax.set_xlim(lo, hi)
    ax.set_ylim(0, top)
    ax.set_xlabel("input speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    which = f"gear {g.gear}: {' '.join(g.engaged)}"
    ax.set_title(which if title is None else f"{title}\n{which}", fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    fig = figure_of(ax)
    if made:
        fig.tight_layout()
    return fig

"""Pictures: the transmission graph in the style of the paper's Figs. 3 and 4.

Bodies are nodes, one column per planetary set (ring on top, planets, carrier, sun at the
bottom); gear meshes are dashed, shafts, links and planet bearings (revolute pairs) solid,
clutches and brakes drawn with their id; engaged elements are red and the bodies they merge
share a colour; held bodies are dark. matplotlib is imported here only, so the rest of the
package does not need it.
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx

from ..config.schema import GROUND
from ..structure.graph import coordinates_of, edges_of
from ..structure.topology import merge

_Y = {
    "ring": 3.0,
    "planet": 2.0,
    "planet_outer": 2.3,
    "planet_inner": 1.7,
    "planet_long": 2.3,
    "planet_short": 1.7,
    "sun": 0.0,
    "sun_short": -0.4,
    "sun_long": 0.3,
}
_PALETTE = ["#4c9be8", "#f2a93b", "#6cc46c", "#c77dd8", "#e8d44c", "#53c8c8", "#e87c9b"]


def _layout(t, g: nx.MultiGraph) -> dict[str, tuple[float, float]]:
    pos: dict[str, tuple[float, float]] = {}
    col = 0.0
    for ps in t.planetary_sets:
        for role, body in ps.members.items():
            if body in pos:
                continue
            dx = 0.45 if role.startswith("planet") else 0.0
            if role == "planet_short":
                dx = 0.25
            pos[body] = (col + dx, _Y.get(role, 1.0))
        pos.setdefault(ps.carrier, (col, 1.1))
        col += 1.6
    rest = [n for n in coordinates_of(g) if g.nodes[n]["body"] not in pos]
    for k, name in enumerate(rest):
        pos[name] = (col + 0.9 * (k // 4), 0.9 * (k % 4))
    # individual planets: fan copies of one planet around its lumped position
    for name in coordinates_of(g):
        body = g.nodes[name]["body"]
        if name not in pos and body in pos:
            x, y = pos[body]
            k = int(name.rsplit(".", 1)[1])
            pos[name] = (x + 0.12 * (k - 1), y + 0.18 * (k - 1))
    return pos


def draw_topology(t, g: nx.MultiGraph, engaged=(), path: str | Path | None = None):
    """Draw the graph of ``t`` with ``engaged`` highlighted; save to ``path`` (SVG, PNG, PDF)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    topo = merge(g, engaged)
    on = set(topo.engaged)
    pos = _layout(t, g)
    width = max(x for x, _ in pos.values()) + 1.5
    fig, ax = plt.subplots(figsize=(max(6.0, 1.6 * width), 5.2))

    def line(a, b, **kw):
        (xa, ya), (xb, yb) = pos[a], pos[b]
        ax.plot([xa, xb], [ya, yb], zorder=1, **kw)

    def ground_at(a, label, color, lw):
        """A hatched ground symbol above a top body, below a bottom one, beside the rest."""
        x, y = pos[a]
        if 0.5 <= y <= 1.5:  # carriers: to the left, clear of the column's meshes
            gx = x - 0.55
            ax.plot([x, gx], [y, y], color=color, lw=lw, zorder=1)
            ax.plot([gx, gx], [y - 0.18, y + 0.18], color="k", lw=1.5, zorder=1)
            for k in range(4):
                y0 = y - 0.18 + 0.12 * k
                ax.plot([gx, gx - 0.1], [y0, y0 + 0.08], color="k", lw=0.8)
            ax.annotate(label, ((x + gx) / 2 - 0.1, y + 0.08), fontsize=8, color=color)
            return
        gy = y + 0.55 if y >= 1.5 else y - 0.55
        ax.plot([x, x], [y, gy], color=color, lw=lw, zorder=1)
        ax.plot([x - 0.18, x + 0.18], [gy, gy], color="k", lw=1.5, zorder=1)
        for k in range(4):
            x0 = x - 0.18 + 0.12 * k
            dy = 0.1 if gy > y else -0.1
            ax.plot([x0, x0 + 0.08], [gy, gy + dy], color="k", lw=0.8)
        ax.annotate(label, (x + 0.05, (y + gy) / 2), fontsize=8, color=color)

    for m in edges_of(g, "mesh"):
        line(m.gear_a, m.gear_b, color="0.35", ls="--", lw=1.2)
        if m.carrier is not None:
            for planet in (m.gear_a, m.gear_b):
                if g.nodes[planet]["kind"] == "planet":
                    line(planet, m.carrier, color="0.35", lw=1.0)
    for s in edges_of(g, "shaft"):
        if s.b == GROUND or s.a == GROUND:
            ground_at(s.a if s.b == GROUND else s.b, s.id, "0.2", 2.0)
        else:
            line(s.a, s.b, color="0.2", lw=2.5)
            xa, ya = pos[s.a]
            xb, yb = pos[s.b]
            ax.annotate(s.id, ((xa + xb) / 2, (ya + yb) / 2 + 0.08), fontsize=7, ha="center")
    for lk in edges_of(g, "link"):
        if GROUND in (lk.a, lk.b):
            ground_at(lk.a if lk.b == GROUND else lk.b, lk.id, "0.2", 2.5)
        else:
            line(lk.a, lk.b, color="0.2", lw=3.0)
    for c in edges_of(g, "clutch"):
        color, lw = ("#d62728", 3.0) if c.id in on else ("#1f77b4", 1.5)
        (xa, ya), (xb, yb) = pos[c.a], pos[c.b]
        rad = 0.35 if abs(xa - xb) > 0.1 else 0.25
        ax.annotate(
            "",
            (xb, yb),
            (xa, ya),
            arrowprops={
                "arrowstyle": "-",
                "color": color,
                "lw": lw,
                "ls": ":" if c.id not in on else "-",
                "connectionstyle": f"arc3,rad={rad}",
            },
            zorder=1,
        )
        ax.annotate(
            c.id, ((xa + xb) / 2 + 0.2, (ya + yb) / 2), fontsize=8, color=color, weight="bold"
        )
    for b in edges_of(g, "brake"):
        color, lw = ("#d62728", 3.0) if b.id in on else ("#1f77b4", 1.5)
        ground_at(b.body, b.id, color, lw)

    colour = {}
    k = 0
    for grp in topo.groups:
        if len(grp) > 1:
            for name in grp:
                colour[name] = _PALETTE[k % len(_PALETTE)]
            k += 1
    for name in coordinates_of(g):
        x, y = pos[name]
        face = "0.3" if name in topo.held else colour.get(name, "white")
        ax.scatter([x], [y], s=520, c=face, edgecolors="k", zorder=3)
        ax.annotate(
            name,
            (x, y),
            ha="center",
            va="center",
            fontsize=7,
            zorder=4,
            color="white" if name in topo.held else "k",
        )
    marks = [t.input, t.output]
    for name, label in zip(marks, ["in", "out"]):
        x, y = pos[name]
        ax.annotate(
            label, (x - 0.42, y + 0.12), fontsize=8, color="#2ca02c", weight="bold", zorder=5
        )
    title = t.title + "\nengaged: " + (", ".join(topo.engaged) or "none")
    ax.set_title(title, fontsize=10)
    xs = [x for x, _ in pos.values()]
    ys = [y for _, y in pos.values()]
    ax.set_xlim(min(xs) - 0.9, max(xs) + 0.6)
    ax.set_ylim(min(ys) - 0.9, max(ys) + 0.9)
    ax.set_axis_off()
    ax.set_aspect("equal")
    handles = [
        plt.Line2D([], [], color="0.35", ls="--", label="gear mesh"),
        plt.Line2D([], [], color="0.2", lw=2.5, label="shaft / revolute pair"),
        plt.Line2D([], [], color="#1f77b4", ls=":", label="open clutch / brake"),
        plt.Line2D([], [], color="#d62728", lw=3, label="engaged"),
    ]
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False
    )
    fig.tight_layout()
    if path is not None:
        fig.savefig(path)
        plt.close(fig)
    return fig


def plot_mode_shapes(t, m, path) -> None:
    """Bar chart of each elastic mode's shape over the bodies (mass-normalised)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    n = len(m.omega)
    cols = min(n, 3)
    rows = max(1, -(-n // cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.6 * rows), squeeze=False)
    x = np.arange(len(m.bodies))
    for k in range(rows * cols):
        ax = axes[k // cols][k % cols]
        if k >= n:
            ax.set_axis_off()
            continue
        shape = m.body_shapes[:, k]
        shape = shape / np.abs(shape).max()
        ax.bar(x, shape, color=["#d62728" if v < 0 else "#1f77b4" for v in shape])
        ax.set_xticks(x, m.bodies, rotation=90, fontsize=6)
        ax.set_ylim(-1.1, 1.1)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_title(f"mode {k + 1}: {m.frequencies_hz[k]:.1f} Hz", fontsize=8)
    fig.suptitle(f"{t.title}\nengaged: {', '.join(m.engaged) or 'none'}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_simulation(t, result, path) -> None:
    """Member speeds in rpm, one panel per planetary set (the paper's Figs. 11–12), shifts
    marked; bodies outside the sets in a last panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    panels = [(f"set {ps.id}", [b for b in ps.members.values()] + [ps.carrier]) for ps in
              t.planetary_sets]  # fmt: skip
    placed = {b for _, bodies in panels for b in bodies}
    rest = [b for b in result.bodies if b not in placed]
    if rest:
        panels.append(("other bodies", rest))
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.6 * len(panels)), sharex=True,
                             squeeze=False)  # fmt: skip
    shifts = sorted({ev[0] for ev in result.events if ev[1] in ("engage", "release")})
    rpm = 30.0 / np.pi
    for ax, (title, bodies) in zip(axes[:, 0], panels):
        for b in dict.fromkeys(bodies):
            if b in result.bodies:
                ax.plot(result.t, result.speed(b) * rpm, lw=0.9, label=b)
        for ts in shifts:
            ax.axvline(ts, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel("speed [rpm]")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7, loc="upper right", ncol=4)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(t.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

"""Campbell diagram of one gear: mesh frequencies against natural frequencies.

A planetary set's mesh frequency is Z_r·|ω_r − ω_c| = Z_s·|ω_s − ω_c| (per second, /2π for
Hz), the same for every mesh of the set; a fixed-axis pair's is Z_a·|ω_a|. In a drive state every speed is a fixed multiple of
the input speed (the rigid view), so each mesh order is a straight line through the origin
against input speed and crosses each natural frequency at one speed per harmonic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..structure.graph import MeshEdge
from .kinematics import StateResult


@dataclass(frozen=True)
class MeshOrder:
    """Mesh frequency per input speed: f [Hz] = order · n_in [rpm] / 60."""

    owner: str  # the planetary set or gear pair
    teeth: int
    member: str
    order: float  # mesh events per input revolution
    derived_teeth: bool


@dataclass(frozen=True)
class Crossing:
    owner: str
    harmonic: int
    mode: int  # 1-based elastic mode number
    frequency_hz: float
    speed_rpm: float


def teeth_from_radius(radius: float, module: float, pressure_angle_deg: float = 20.0) -> int:
    """The tooth count whose base radius m·z·cos(α)/2 is nearest ``radius``."""
    return max(1, round(2 * radius / (module * math.cos(math.radians(pressure_angle_deg)))))


def mesh_orders(meshes: list[MeshEdge], state: StateResult, module: float) -> list[MeshOrder]:
    """The mesh order of each planetary set and fixed-axis pair.

    Meshing gears share their tooth-passing rate, so every mesh of one planetary set (a
    Ravigneaux's short- and long-pinion meshes included) has the same order.
    """
    if not state.is_drive:
        raise ValueError("mesh frequencies need a drive state")
    out: list[MeshOrder] = []
    for m in meshes:
        speeds = state.speeds
        wa = speeds[m.gear_a]
        wc = 0.0 if m.carrier is None else speeds[m.carrier]
        if wa is None or wc is None:
            continue  # an idle member: no fixed mesh frequency
        derived = m.teeth_a is None
        z = m.teeth_a if not derived else teeth_from_radius(m.r_a, module)
        order = z * abs(wa - wc)
        if order <= 1e-9:
            continue  # the set turns as a block: no tooth engages
        # meshes of one planet path share their frequency; rounded derived teeth make the
        # copies differ slightly, so compare loosely then
        rtol = 0.05 if derived else 1e-9
        same = [o for o in out if o.owner == m.owner and abs(o.order - order) <= rtol * order]
        if not same:
            out.append(MeshOrder(m.owner, z, m.gear_a, order, derived))
    return out


def crossings(
    orders: list[MeshOrder],
    frequencies_hz: list[float],
    speed_range_rpm: tuple[float, float],
    harmonics: int = 3,
) -> list[Crossing]:
    """Input speeds where a mesh harmonic meets a natural frequency, inside the range."""
    lo, hi = speed_range_rpm
    out = []
    for o in orders:
        if o.order <= 0:
            continue
        for h in range(1, harmonics + 1):
            for k, f in enumerate(frequencies_hz):
                rpm = 60.0 * f / (h * o.order)
                if lo <= rpm <= hi:
                    out.append(Crossing(o.owner, h, k + 1, f, rpm))
    return sorted(out, key=lambda c: c.speed_rpm)


def plot_campbell(
    orders: list[MeshOrder],
    frequencies_hz: list[float],
    found: list[Crossing],
    speed_range_rpm: tuple[float, float],
    harmonics: int,
    title: str,
    path,
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lo, hi = speed_range_rpm
    fig, ax = plt.subplots(figsize=(8, 5.5))
    fmax = 0.0
    for o in orders:
        for h in range(1, harmonics + 1):
            f_hi = h * o.order * hi / 60.0
            fmax = max(fmax, f_hi)
            ax.plot(
                [lo, hi],
                [h * o.order * lo / 60.0, f_hi],
                lw=1.2,
                ls="-" if h == 1 else "--",
                label=f"{o.owner} ×{h} (Z={o.teeth}{'*' if o.derived_teeth else ''})",
            )
    top = fmax * 1.05 if fmax > 0 else max(frequencies_hz, default=1.0)
    for k, f in enumerate(frequencies_hz):
        if f <= top:
            ax.axhline(f, color="0.6", lw=0.8)
            ax.annotate(f"mode {k + 1}: {f:.0f} Hz", (hi, f), fontsize=7, ha="right", va="bottom")
    ax.scatter(
        [c.speed_rpm for c in found],
        [c.frequency_hz for c in found],
        color="#d62728",
        zorder=3,
        s=18,
        label="crossings",
    )
    ax.set_xlim(lo, hi)
    ax.set_ylim(0, top)
    ax.set_xlabel("input speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)

"""Campbell data (mesh orders, elastic frequencies, crossings per gear) as text and JSON."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..analysis.campbell import Campbell


def derived_teeth(c: Campbell) -> bool:
    """Whether any mesh order rests on tooth counts derived from radii."""
    return any(o.derived_teeth for g in c.gears for o in g.orders)


def campbell_dict(c: Campbell, module: float) -> dict[str, Any]:
    """``campbell --json``: per gear its frequencies, mesh orders and crossings; the module
    used where tooth counts were derived (else null)."""
    return {
        "speed_range_rpm": list(c.speed_rpm),
        "harmonics": c.harmonics,
        "derived_teeth_module": module if derived_teeth(c) else None,
        "gears": [
            {
                "gear": g.gear,
                "engaged": list(g.engaged),
                "frequencies_hz": list(g.frequencies_hz),
                "mesh_orders": [
                    {
                        "owner": o.owner,
                        "teeth": o.teeth,
                        "member": o.member,
                        "order": o.order,
                        "derived_teeth": o.derived_teeth,
                    }
                    for o in g.orders
                ],
                "crossings": [dataclasses.asdict(x) for x in g.crossings],
            }
            for g in c.gears
        ],
    }


def campbell_text(title: str, c: Campbell, module: float) -> str:
    """Per gear: its mesh orders (derived tooth counts starred) and the speeds where a
    harmonic meets a mode."""
    lo, hi = c.speed_rpm
    lines = [title]
    if derived_teeth(c):
        lines.append(
            f"tooth counts derived from the base radii with module {module * 1e3:g} mm, "
            "20° pressure angle (marked *)"
        )
    for g in c.gears:
        lines.append(f"\ngear {g.gear} ({' '.join(g.engaged)}), ratio {g.ratio:.4f}")
        for o in g.orders:
            star = "*" if o.derived_teeth else ""
            lines.append(
                f"  mesh {o.owner}: Z={o.teeth}{star} on {o.member}, {o.order:.3f} per input rev"
            )
        if not g.crossings:
            lines.append(f"  no crossing within {lo:g}-{hi:g} rpm up to harmonic {c.harmonics}")
        for x in g.crossings:
            lines.append(
                f"  {x.speed_rpm:9.1f} rpm: {x.owner} ×{x.harmonic} meets mode {x.mode} "
                f"({x.frequency_hz:.1f} Hz)"
            )
    return "\n".join(lines)


def campbell_written(c: Campbell, path: str) -> str:
    return f"\nCampbell diagram of gear {c.gears[0].gear} written to {path}"

"""A simulation run's summary as text and JSON: phases, energy account, solver statistics."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..dynamics.simulate import SimulationResult
    from ..scenario import Scenario


def simulation_dict(source: str, run: SimulationResult) -> dict[str, Any]:
    """``simulate --json``: phases, energy, statistics and the logged events but impacts."""
    return {
        "scenario": source,
        "phases": [dataclasses.asdict(p) for p in run.phases],
        "energy": run.energy,
        "stats": run.stats,
        "events": [list(e) for e in run.events if e[1] != "impact"],
    }


def _phases(run: SimulationResult) -> list[str]:
    lines = [
        f"{'phase [s]':<15} {'engaged':<14} {'ratio':>8} {'peak in':>9} {'peak out':>9} "
        f"{'shift':>7} {'clutch J':>9} {'jerk':>9}"
    ]
    for p in run.phases:
        ratio = f"{p.ratio:8.4f}" if p.ratio is not None else f"{'-':>8}"
        shift = f"{p.shift_time:7.3f}" if p.shift_time is not None else f"{'-':>7}"
        lines.append(
            f"{p.start:6.2f}-{p.end:<8.2f} {p.engaged:<14} {ratio} {p.peak_input_rpm:7.1f}rpm "
            f"{p.peak_output_rpm:7.1f}rpm {shift} {p.clutch_energy:9.3g} {p.peak_output_jerk:9.3g}"
        )
    return lines


def simulation_text(sc: Scenario, run: SimulationResult, written: dict[str, str | None]) -> str:
    """The run per phase, its energy account and cost, and the files written (``written``
    maps what, "samples" or "plot", to its path or None)."""
    lines = [sc.title, f"{sc.drivetrain.title}; {sc.duration:g} s, step {sc.data.step:g} s"]
    lines += _phases(run)
    e = run.energy
    lines.append(
        f"energy [J]: source work {e['source_work']:.5g}; stored {e['stored_initial']:.3g} -> "
        f"{e['stored_final']:.3g}; dissipated: damping {e['damping']:.4g}, clutch slip "
        f"{e['clutch_slip']:.4g}, friction {e['friction']:.4g}, drag {e['drag']:.4g}, "
        f"impacts {e['impacts']:.3g}; balance error {e['balance_error']:.2g}"
    )
    st = run.stats
    lines.append(
        f"{st['steps']} steps ({st['steps_tried']} tried), {st['contact_changes']} contact "
        f"changes, {st['events']} logged events, {st['systems']} linear systems, "
        f"{st['wall_s']:.2f} s wall"
    )
    lines += [f"{what} written to {path}" for what, path in written.items() if path]
    return "\n".join(lines)

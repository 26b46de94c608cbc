"""Results as text tables, JSON-ready dicts and CSV. No analysis happens here."""

from __future__ import annotations

import csv
from fractions import Fraction
from pathlib import Path

from ..analysis.kinematics import Gear, GearTable, StateResult


def _frac(x: Fraction | None) -> str | None:
    return None if x is None else str(x)


def _elements(state: tuple[str, ...]) -> str:
    return " ".join(state) or "-"


def state_dict(r: StateResult, mesh_counts: dict[str, int]) -> dict:
    """One clutch state for ``--json``."""
    out: dict = {
        "engaged": list(r.engaged),
        "kind": r.kind,
        "dof": r.dof,
        "ratio": r.ratio,
        "ratio_exact": _frac(r.ratio_exact),
    }
    if not r.is_drive:
        return out
    out.update(
        {
            "statically_indeterminate": r.indeterminate,
            "redundant_constraints": r.redundancy,
            "idle": list(r.idle),
            "speeds": r.speeds,
            "slip_speeds": r.slips,
            "output_torque": r.output_torque,
            "reaction_torques": r.reactions,
            "housing_torque": r.housing_torque,
            "shaft_torques": r.shaft_torques,
            "mesh_forces": {
                mid: None
                if f is None
                else {"total": f, "per_planet": f / mesh_counts[mid], "planets": mesh_counts[mid]}
                for mid, f in r.mesh_forces.items()
            },
        }
    )
    return out


def gear_dict(gear: Gear) -> dict:
    return {
        "gear": gear.name,
        "ratio": gear.ratio,
        "ratio_exact": _frac(gear.ratio_exact),
        "step": gear.step,
        "states": [list(s) for s in gear.states],
    }


def table_dict(gt: GearTable) -> dict:
    return {
        "forward": [gear_dict(g) for g in gt.forward],
        "reverse": [gear_dict(g) for g in gt.reverse],
        "spread": gt.spread,
        "shifts": [
            {
                "from": s.from_gear,
                "to": s.to_gear,
                "release": s.release,
                "apply": s.apply,
                "from_state": list(s.from_state),
                "to_state": list(s.to_state),
            }
            for s in gt.shifts
        ],
    }


def _ratio_text(ratio: float, exact: Fraction | None) -> str:
    text = f"{ratio:8.4f}"
    if exact is not None:
        text += f"  ({exact})"
    return text


def gear_table_text(gt: GearTable, dof: dict[tuple[str, ...], int]) -> str:
    # exact ratios of long trains run to many digits: the column is as wide as its longest
    w = max([12] + [len(str(g.ratio_exact)) for g in (*gt.forward, *gt.reverse) if g.ratio_exact])
    lines = [f"{'gear':<5} {'engaged':<24} {'ratio':>9} {'exact':>{w}} {'step':>6}  dof"]
    for gear in (*gt.forward, *gt.reverse):
        for k, state in enumerate(gear.states):
            first = k == 0
            name = gear.name if first else ""
            ratio = f"{gear.ratio:9.4f}" if first else f"{'(same)':>9}"
            exact = gear.ratio_exact
            exact_text = str(exact) if first and exact is not None else ""
            step = f"{gear.step:6.3f}" if gear.step is not None and first else ""
            lines.append(
                f"{name:<5} {_elements(state):<24} {ratio} {exact_text:>{w}} {step:>6}  {dof[state]}"
            )
    if gt.spread is not None:
        lines.append(f"spread (gear 1 / gear {len(gt.forward)}): {gt.spread:.3f}")
    single = sorted({(s.from_gear, s.to_gear) for s in gt.shifts})
    neighbours = [
        f"{a}->{b}"
        for a, b in single
        if not a.startswith("R") and not b.startswith("R") and int(b) == int(a) + 1
    ]
    lines.append(
        f"clutch-to-clutch shifts (one element released, one applied): {len(gt.shifts)}; "
        f"between neighbouring gears: {', '.join(neighbours) or 'none'}"
    )
    return "\n".join(lines)


def states_text(results: list[StateResult]) -> str:
    lines = [f"{'engaged':<28} {'kind':<12} {'dof':>3}  ratio"]
    for r in results:
        ratio = "" if r.ratio is None else _ratio_text(r.ratio, r.ratio_exact).strip()
        flags = []
        if r.indeterminate:
            flags.append(f"statically indeterminate ({r.redundancy} redundant)")
        if r.idle:
            flags.append("idle: " + " ".join(r.idle))
        extra = ("   " + "; ".join(flags)) if flags else ""
        lines.append(f"{_elements(r.engaged):<28} {r.kind:<12} {r.dof:>3}  {ratio}{extra}")
    return "\n".join(lines)


def write_gear_csv(gt: GearTable, path: str | Path) -> None:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["gear", "engaged", "ratio", "ratio_exact", "step"])
        for gear in (*gt.forward, *gt.reverse):
            for state in gear.states:
                w.writerow(
                    [
                        gear.name,
                        " ".join(state),
                        repr(gear.ratio),
                        _frac(gear.ratio_exact) or "",
                        "" if gear.step is None else repr(gear.step),
                    ]
                )

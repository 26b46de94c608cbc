"""Time for the modes (undamped and damped) of every drive state of the ev-mst preset.

python benchmarks/bench_modal.py
"""

from __future__ import annotations

from _timing import baseline, median_time, report

import plantrain as pt
from plantrain import structure
from plantrain.analysis.kinematics import analyse_all, gear_table
from plantrain.analysis.modal import modes


def main() -> None:
    g = structure.build_graph(pt.load("ev-mst").transmission)
    drives = [s for gear in gear_table(analyse_all(g)).forward for s in gear.states]

    def all_gears(damped: bool) -> None:
        full = structure.assemble(g)
        for s in drives:
            modes(full, structure.reduce(full, structure.merge(g, s)), damped=damped)

    base = baseline()
    print(f"baseline (100 × eigh 16×16): {base * 1e3:.2f} ms")
    report(
        f"modes of {len(drives)} drive states, undamped",
        median_time(lambda: all_gears(False)),
        base,
        0.050,
    )
    report(
        f"modes of {len(drives)} drive states, with damped modes",
        median_time(lambda: all_gears(True)),
        base,
        0.050,
    )


if __name__ == "__main__":
    main()

"""Time to merge and reduce M, C, K for all 64 clutch states of the ev-mst preset.

python benchmarks/bench_assembly.py
"""

from __future__ import annotations

from _timing import baseline, median_time, report

import plantrain as pt
from plantrain import structure


def main() -> None:
    g = structure.build_graph(pt.load("ev-mst").transmission)
    state_list = list(structure.states(g))

    def all_states() -> None:
        full = structure.assemble(g)
        for s in state_list:
            structure.reduce(full, structure.merge(g, s))

    base = baseline()
    print(f"baseline (100 × eigh 16×16): {base * 1e3:.2f} ms")
    report(
        f"assemble + reduce {len(state_list)} states (ev-mst)", median_time(all_states), base, 0.050
    )


if __name__ == "__main__":
    main()

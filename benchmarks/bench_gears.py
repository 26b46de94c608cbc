"""Time to enumerate and solve every clutch state (rigid view): ev-mst (64 states) and a
10-element transmission (1024 states: the 8HP70 with five extra brakes, one on each
otherwise unheld member).

    python benchmarks/bench_gears.py
"""

from __future__ import annotations

from pathlib import Path

from _timing import baseline, median_time, report

import plantrain as pt
from plantrain import structure
from plantrain.analysis.kinematics import analyse_all, gear_table

ROOT = Path(__file__).resolve().parents[1]


def ten_element_graph():
    text = (ROOT / "configs" / "zf_8hp70.yaml").read_text()
    extra = "".join(f"  - {{id: X{b}, body: {b}}}\n" for b in ("c1", "c2", "c3", "s3", "c4"))
    return structure.build_graph(pt.loads(text + extra, "8hp70+5 brakes").transmission)


def main() -> None:
    g_mst = structure.build_graph(pt.load("ev-mst").transmission)
    g_10 = ten_element_graph()
    base = baseline()
    print(f"baseline (100 × eigh 16×16): {base * 1e3:.2f} ms")
    report(
        "ev-mst: 64 states classified + gear table",
        median_time(lambda: gear_table(analyse_all(g_mst))),
        base,
        0.020,
    )
    t10 = median_time(lambda: gear_table(analyse_all(g_10)), repeat=5)
    report("10 elements: 1024 states classified + gear table", t10, base, 1.0)


if __name__ == "__main__":
    main()

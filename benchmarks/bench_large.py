"""Time to enumerate and solve every clutch state (rigid view) of a large transmission: a chain
of ``n_sets`` simple planetary sets with ``n_brakes`` brakes (default 200 sets, 10 brakes,
1024 states), as ``plantrain gears`` runs it (``analyse_all``).

    python benchmarks/bench_large.py [--sets 200] [--brakes 10] [--repeat 5] [--radii]
    python benchmarks/bench_large.py --sample 3      # k states of each kind, for slow code
    python benchmarks/bench_large.py --elements      # `gears` time against the element count

The chain: the first ``n_brakes`` sets come in pairs that share their sun and their carrier,
each ring with a brake (one brake of a pair engaged: a reduction, both: a tie-up, none: a
neutral); an odd last brake holds the ring of a set on its own. Every other set has its ring
linked to ground and works alternately as a reduction (sun in, carrier out) and an overdrive
(carrier in, sun out), so the overall ratio stays of order one; the last one is a reduction.
Each stage's output is linked to the next stage's input. Input: the first sun; output: the
last carrier.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

from _timing import baseline, report

import plantrain as pt
from plantrain import structure
from plantrain.analysis.kinematics import analyse_all, analyse_state, gear_table, rigid_model
from plantrain.output import report as text_report
from plantrain.structure.graph import edges_of

ROOT = Path(__file__).resolve().parents[1]


def set_teeth(k: int) -> tuple[int, int, int]:
    """(sun, planet, ring) teeth of set k (1-based): varied so no two neighbours match."""
    zs = 24 + (5 * k) % 13
    zp = 16 + (7 * k) % 9
    return zs, zp, zs + 2 * zp


def stage_roles(n_sets: int, n_brakes: int) -> list[tuple[str, list[int]]]:
    """The stages in chain order: ("pair", [a, b]), ("brake", [k]), ("down"|"up", [k])."""
    if not 0 <= n_brakes <= n_sets:
        raise ValueError("need 0 <= n_brakes <= n_sets")
    stages: list[tuple[str, list[int]]] = []
    k = 1
    while k + 1 <= n_brakes:
        stages.append(("pair", [k, k + 1]))
        k += 2
    if k == n_brakes:
        stages.append(("brake", [k]))
        k += 1
    n_fixed = n_sets - k + 1
    for j in range(n_fixed):
        # the last fixed set is a reduction, the one before an overdrive, and so on
        stages.append(("down" if (n_fixed - 1 - j) % 2 == 0 else "up", [k + j]))
    return stages


def chain_yaml(n_sets: int = 200, n_brakes: int = 10, radii: bool = False) -> str:
    """The transmission file of the chain described in this module's docstring; with
    ``radii`` the sets give base radii (1 mm per tooth) instead of teeth, so nothing is exact."""
    lines = [
        f"title: chain of {n_sets} simple sets, {n_brakes} brakes",
        "input: s1",
        "output: OUT",
        "mesh_defaults: {stiffness: 3.0e8, damping: 500}",
        "bodies:",
    ]
    for k in range(1, n_sets + 1):
        lines += [
            f"  - {{id: s{k}, kind: sun, inertia: 1.0e-3}}",
            f"  - {{id: p{k}, kind: planet, inertia: 5.0e-5}}",
            f"  - {{id: c{k}, kind: carrier, inertia: 1.0e-2}}",
            f"  - {{id: r{k}, kind: ring, inertia: 5.0e-3}}",
        ]
    lines.append("planetary_sets:")
    for k in range(1, n_sets + 1):
        zs, zp, zr = set_teeth(k)
        size = (
            f"radii: {{sun: {zs / 1000}, planet: {zp / 1000}, ring: {zr / 1000}}}"
            if radii
            else f"teeth: {{sun: {zs}, planet: {zp}, ring: {zr}}}, module: 0.002"
        )
        lines.append(
            f"  - {{id: PS{k}, carrier: c{k}, members: {{sun: s{k}, planet: p{k}, ring: r{k}}}, "
            f"planets: 3, {size}}}"
        )
    links, brakes = [], []
    prev_out = None
    stages = stage_roles(n_sets, n_brakes)
    for role, ks in stages:
        if role == "pair":
            a, b = ks
            links += [(f"s{a}", f"s{b}"), (f"c{a}", f"c{b}")]
            brakes += [f"r{a}", f"r{b}"]
            inp, out = f"s{a}", f"c{a}"
        elif role == "brake":
            brakes.append(f"r{ks[0]}")
            inp, out = f"s{ks[0]}", f"c{ks[0]}"
        else:
            links.append((f"r{ks[0]}", "ground"))
            inp, out = (f"s{ks[0]}", f"c{ks[0]}") if role == "down" else (f"c{ks[0]}", f"s{ks[0]}")
        if prev_out is not None:
            links.append((prev_out, inp))
        prev_out = out
    text = "\n".join(lines) + "\n"
    text = text.replace("output: OUT", f"output: {prev_out}")
    text += "links:\n" + "".join(
        f"  - {{id: L{i + 1}, between: [{a}, {b}]}}\n" for i, (a, b) in enumerate(links)
    )
    if brakes:
        text += "brakes:\n" + "".join(
            f"  - {{id: B{i + 1}, body: {body}}}\n" for i, body in enumerate(brakes)
        )
    return text


def chain_graph(n_sets: int = 200, n_brakes: int = 10, radii: bool = False):
    text = chain_yaml(n_sets, n_brakes, radii)
    return structure.build_graph(pt.loads(text, f"chain-{n_sets}-{n_brakes}").transmission)


def hp8_graph(n_elements: int):
    """The 8HP70 (five elements) with extra brakes, then extra clutches, up to n_elements (21)."""
    text = (ROOT / "configs" / "zf_8hp70.yaml").read_text()
    brakes = ["c1", "c2", "c3", "s3", "c4", "r2", "r3", "s4"]
    clutches = [("c1", "c3"), ("c2", "c3"), ("s1", "c4"), ("r1", "c3"), ("c1", "c2"),
                ("r1", "s3"), ("s1", "c3"), ("c2", "r1")]  # fmt: skip
    k = n_elements - 5
    if not 0 <= k <= len(brakes) + len(clutches):
        raise ValueError("5 to 21 elements")
    nc = max(0, k - len(brakes))
    more = "".join(f"  - {{id: Y{a}{b}, between: [{a}, {b}]}}\n" for a, b in clutches[:nc])
    text = text.replace("clutches:\n", "clutches:\n" + more)
    text += "".join(f"  - {{id: X{b}, body: {b}}}\n" for b in brakes[: min(k, len(brakes))])
    return structure.build_graph(pt.loads(text, f"8hp70+{k}").transmission)


def gears_run(g) -> float:
    """Seconds for what ``plantrain gears`` computes: every state, the gear table, its text."""
    t0 = time.perf_counter()
    results = analyse_all(g)
    table = gear_table(results)
    text_report.gear_table_text(table, {r.engaged: r.dof for r in results})
    return time.perf_counter() - t0


def _times(fn, repeat: int) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def element_scan() -> None:
    """Time ``gears`` against the element count, and where it would reach one minute."""
    for label, make, counts in (
        ("8HP70 + elements", hp8_graph, (10, 12, 14, 16)),
        ("200-set chain", lambda n: chain_graph(200, n), (10, 12, 14, 16)),
    ):
        for n in counts:
            g = make(n)
            t = gears_run(g)
            per = t / 2**n
            reach = n + math.log2(60.0 / t)
            print(
                f"{label:<18} {n:2d} elements {2**n:6d} states: {t:7.2f} s, "
                f"{per * 1e3:.3f} ms per state; one minute at ≈ {reach:.1f} elements",
                flush=True,
            )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sets", type=int, default=200)
    ap.add_argument("--brakes", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--radii", action="store_true", help="radii instead of teeth: no exact ratios")
    ap.add_argument("--sample", type=int, default=None, help="time this many states of each kind")
    ap.add_argument("--elements", action="store_true", help="scan the element count")
    args = ap.parse_args()
    base = baseline()
    print(f"baseline (100 × eigh 16×16): {base * 1e3:.2f} ms")
    if args.elements:
        element_scan()
        return
    g = chain_graph(args.sets, args.brakes, args.radii)
    label = f"{args.sets} sets, {args.brakes} brakes"
    all_states = list(structure.states(g))
    if args.sample is not None:
        sampled(g, all_states, args.sample, label)
        return
    analyse_all(g, all_states[:1])  # imports, compiled code
    times = _times(lambda: analyse_all(g, all_states), args.repeat)
    t = statistics.median(times)
    report(f"{label}: {len(all_states)} states", t, base)
    print(
        f"{'':<52} per state {t / len(all_states) * 1e3:9.3f} ms   total {t:.2f} s "
        f"(median of {args.repeat}, model built in each)"
    )


def sampled(g, all_states: list[tuple[str, ...]], k: int, label: str) -> None:
    """For code too slow to run every state: time k drive and k other states one by one and
    estimate the total as model + n_drive·mean_drive + n_other·mean_other (the kinds from
    chain_kind, the rule of the module docstring, not from the code timed)."""
    t0 = time.perf_counter()
    rm = rigid_model(g)
    t_model = time.perf_counter() - t0
    roles = stage_roles(*_sizes(g))
    drives = [s for s in all_states if chain_kind(roles, s) == "drive"]
    others = [s for s in all_states if chain_kind(roles, s) != "drive"]
    step_d, step_o = max(1, len(drives) // k), max(1, len(others) // k)
    t_d = _times_each(rm, drives[::step_d][:k])
    t_o = _times_each(rm, others[::step_o][:k])
    total = t_model + len(drives) * statistics.mean(t_d) + len(others) * statistics.mean(t_o)
    print(f"{label}: model {t_model:.2f} s")
    print(f"  drive states {len(drives):5d}: median {statistics.median(t_d) * 1e3:10.2f} ms each")
    print(f"  other states {len(others):5d}: median {statistics.median(t_o) * 1e3:10.2f} ms each")
    n = len(all_states)
    print(f"  estimated total {total:.1f} s, {total / n * 1e3:.2f} ms per state over {n} states")


def _times_each(rm, sts: list[tuple[str, ...]]) -> list[float]:
    out = []
    for s in sts:
        t0 = time.perf_counter()
        analyse_state(rm, s)
        out.append(time.perf_counter() - t0)
    return out


def _sizes(g) -> tuple[int, int]:
    n_sets = sum(1 for e in edges_of(g, "mesh")) // 2
    return n_sets, len(edges_of(g, "brake"))


def chain_kind(roles: list[tuple[str, list[int]]], engaged: tuple[str, ...]) -> str:
    """The class of a state of the chain, stage by stage from the input (brake B(i+1) holds
    the ring of set i+1 for the brake sets, which come first).

    The shaft into a stage is driven (turns with the input), free or held. A pair with one
    brake, or a single brake set with its brake, passes it on; with no brake its carrier is
    free whatever its sun does; with both brakes sun and carrier stand: a tie-up if the sun
    was driven, else the shaft after it is held. Fixed stages pass it on.
    """
    on = {int(e[1:]) for e in engaged}
    flow = "driven"
    for role, ks in roles:
        if role in ("pair", "brake"):
            n_on = sum(k in on for k in ks)
            if n_on == 0:
                flow = "free"
            elif n_on == 2:
                if flow == "driven":
                    return "tie-up"
                flow = "held"
    return {"driven": "drive", "free": "neutral", "held": "output-held"}[flow]


if __name__ == "__main__":
    main()

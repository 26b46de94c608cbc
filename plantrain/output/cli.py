"""The ``plantrain`` command line.

Exit codes: 0 success, 2 bad input (a file, a preset name or an argument), 1 internal error.
Set ``PLANTRAIN_DEBUG=1`` to see the traceback of an internal error.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import traceback
from collections import Counter
from collections.abc import Sequence

import numpy as np

from ..config import presets
from ..config.limits import too_many_coordinates, too_many_harmonics
from ..config.loading import load
from ..config.schema import require_radii
from ..errors import ConfigError, ModelError, OutputError, PlantrainError, TopologyError
from ..structure.assembly import assemble, reduce
from ..structure.graph import build_graph, edges_of
from ..structure.topology import merge
from .files import check_outputs, replacing

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT = 0, 1, 2


class _UsageError(Exception):
    """A bad command-line argument (argparse's own errors exit 2 as well)."""

    def __init__(self, message: str, hint: str | None = None):
        super().__init__(message + (f"\n    hint: {hint}" if hint else ""))


def _emit_json(obj: object) -> None:
    json.dump(obj, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def _matrix(a: np.ndarray) -> list[list[float]]:
    return [[float(x) for x in row] for row in a]


def _print_warnings(*sources) -> None:
    for source in sources:
        for w in source.warnings:
            print("warning: " + w.format(), file=sys.stderr)


def _model_graph(t, planets: str = "lumped", radii: bool = False):
    """The graph of ``t``; one coordinate per planet only where that model stays tractable;
    with ``radii``, for matrices, which need every mesh's radii."""
    if radii:
        require_radii(t)
    if planets == "individual":
        too_much = too_many_coordinates(t)
        if too_much is not None:
            raise _UsageError(too_much.message, too_much.hint)
    return build_graph(t, planets=planets)


# ------------------------------------------------------------------------------ commands


def cmd_presets(args: argparse.Namespace) -> int:
    for name, path in presets.available().items():
        title = load(path).title
        print(f"{name:<16} {title}")
    return EXIT_OK


def cmd_validate(args: argparse.Namespace) -> int:
    from ..config.io import read_yaml
    from ..config.loading import is_scenario, resolve
    from ..config.scenario import parse_scenario
    from ..config.schema import parse_transmission

    data, smap = read_yaml(resolve(args.source))
    if is_scenario(data):
        sc, t = parse_scenario(data, smap)
        _print_warnings(t, sc)
        print(f"ok: {smap.file}: scenario '{sc.title}' on '{t.title}', {sc.duration:g} s, "
              f"{len(sc.schedule)} scheduled events")  # fmt: skip
        return EXIT_OK
    t = parse_transmission(data, smap)
    _print_warnings(t)
    n_sets = len(t.planetary_sets)
    print(
        f"ok: {t.source}: '{t.title}': {len(t.bodies)} bodies, {n_sets} planetary sets, "
        f"{len(t.gear_pairs)} gear pairs, {len(t.shafts)} shafts, {len(t.clutches)} clutches, "
        f"{len(t.brakes)} brakes; input {t.input}, output {t.output}"
    )
    return EXIT_OK


def cmd_matrices(args: argparse.Namespace) -> int:
    t = load(args.source)
    _print_warnings(t)
    g = _model_graph(t, args.planets, radii=True)
    system = reduce(assemble(g), merge(g, args.engage))
    if args.json:
        _emit_json(
            {
                "source": t.source,
                "engaged": list(system.engaged),
                "coordinates": list(system.coordinates),
                "groups": [list(grp) for grp in system.groups],
                "held": list(system.topology.held),
                "M": _matrix(system.M),
                "C": _matrix(system.C),
                "K": _matrix(system.K),
            }
        )
        return EXIT_OK
    engaged = ", ".join(system.engaged) or "none"
    print(f"{t.title}\nengaged: {engaged}")
    print(f"{len(system.coordinates)} coordinates (absolute rotations, rad):")
    for k, grp in enumerate(system.groups):
        print(f"  {k:>3}  {' + '.join(grp):<24} I = {system.M[k, k]:.6g} kg·m²")
    if system.topology.held:
        print(f"held to ground: {', '.join(system.topology.held)}")
    with np.printoptions(precision=3, linewidth=200, suppress=False):
        print("K [N·m/rad]:")
        print(system.K)
        print("C [N·m·s/rad]:")
        print(system.C)
    return EXIT_OK


_IMAGE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff", ".webp")


def _image_path(text: str) -> str:
    """An output picture path whose suffix matplotlib can write."""
    if not text.lower().endswith(_IMAGE_SUFFIXES):
        raise argparse.ArgumentTypeError(
            f"'{text}': give a picture file ending in {', '.join(_IMAGE_SUFFIXES)}"
        )
    return text


def _positive(kind: type, name: str):
    """An argparse type: a number of ``kind`` greater than zero."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text[:40]}' is not {name}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
        if not value > 0:
            raise argparse.ArgumentTypeError(f"'{text}' must be > 0")
        return value

    return parse


def _parse_state(text: str) -> list[str]:
    return [part for part in text.replace(",", " ").split() if part]


def cmd_modes(args: argparse.Namespace) -> int:
    from ..analysis.kinematics import MAX_ENUMERATED_ELEMENTS, analyse_all, gear_table, state_count
    from . import report

    t = load(args.source)
    _print_warnings(t)
    check_outputs([args.csv], [t.source])
    only = [_parse_state(s) for s in args.state] if args.state else None
    if only is None and len(t.elements) > MAX_ENUMERATED_ELEMENTS:
        raise _UsageError(
            f"{t.source} has {len(t.elements)} shift elements: {state_count(t)} clutch "
            f"states, more than the full enumeration handles ({MAX_ENUMERATED_ELEMENTS} "
            "elements)",
            f"analyse the states you mean with --state, e.g. --state {','.join(t.element_ids[:2])}",
        )
    g = build_graph(t)
    results = analyse_all(g, only)
    table = gear_table(results)
    shown = results if (args.all or only is not None) else [r for r in results if r.is_drive]
    if args.csv:
        with replacing(args.csv) as tmp:
            report.write_gear_csv(table, tmp)
    if args.json:
        counts = {m.id: m.count for m in edges_of(g, "mesh")}
        _emit_json(
            {
                "source": t.source,
                "input": t.input,
                "output": t.output,
                "elements": t.element_ids,
                "states": [report.state_dict(r, counts) for r in shown],
                "gears": report.table_dict(table),
            }
        )
        return EXIT_OK
    print(f"{t.title}\ninput {t.input}, output {t.output}; elements: {' '.join(t.element_ids)}")
    kinds = Counter(r.kind for r in results)
    print(f"{len(results)} states: " + ", ".join(f"{v} {k}" for k, v in sorted(kinds.items())))
    print()
    if args.all or only is not None:
        print(report.states_text(shown))
    else:
        dof = {r.engaged: r.dof for r in results}
        print(report.gear_table_text(table, dof))
    if args.csv:
        print(f"gear table written to {args.csv}")
    return EXIT_OK


def cmd_draw(args: argparse.Namespace) -> int:
    from .plot import draw_topology

    t = load(args.source)
    _print_warnings(t)
    check_outputs([args.output], [t.source])
    g = _model_graph(t, args.planets)
    with replacing(args.output) as tmp:
        draw_topology(t, g, args.engage, tmp)
    print(f"wrote {args.output}")
    return EXIT_OK


def _modes_dict(m) -> dict:
    def clean(a):
        return [None if not np.isfinite(x) else float(x) for x in a]

    return {
        "engaged": list(m.engaged),
        "coordinates": list(m.coordinates),
        "rigid_body_modes": m.rigid_body_modes,
        "frequencies_hz": clean(m.frequencies_hz),
        "frequencies_rad_s": clean(m.omega),
        "damped_frequencies_hz": clean(m.damped_omega / (2 * np.pi)),
        "damping_ratios": clean(m.damping_ratios),
        "shapes": [clean(m.shapes[:, k]) for k in range(m.shapes.shape[1])],
        "body_shapes": {
            "bodies": list(m.bodies),
            "modes": [clean(m.body_shapes[:, k]) for k in range(m.body_shapes.shape[1])],
        },
        "strain_energy_shares": {k: clean(v) for k, v in m.strain_shares.items()},
        "kinetic_energy_shares": {k: clean(v) for k, v in m.kinetic_shares.items()},
        "warnings": list(m.warnings),
    }


def _modes_text(m, top: int = 3) -> str:
    def _cell(x: float, width: int, digits: int) -> str:
        # fixed point while it fits the column, else 4 significant digits (extreme inertias)
        fixed = f"{x:{width}.{digits}f}"
        return fixed if len(fixed) <= width else f"{x:{width}.4g}"

    lines = [
        f"engaged: {', '.join(m.engaged) or 'none'}; {len(m.coordinates)} coordinates, "
        f"{m.rigid_body_modes} rigid-body mode(s)",
        f"{'mode':>4} {'f [Hz]':>11} {'ω [rad/s]':>12} {'ζ':>8}  strain energy mostly in ; "
        "kinetic energy mostly in",
    ]
    for k in range(len(m.omega)):
        se = sorted(m.strain_shares.items(), key=lambda kv: -kv[1][k])[:top]
        ke = sorted(m.kinetic_shares.items(), key=lambda kv: -kv[1][k])[:top]
        se_t = " ".join(f"{n} {100 * v[k]:.0f}%" for n, v in se if v[k] >= 0.05)
        ke_t = " ".join(f"{n} {100 * v[k]:.0f}%" for n, v in ke if v[k] >= 0.05)
        zeta = m.damping_ratios[k]
        zeta_t = _cell(zeta, 8, 4) if np.isfinite(zeta) else f"{'-':>8}"  # not given: warnings
        lines.append(
            f"{k + 1:>4} {_cell(m.frequencies_hz[k], 11, 2)} {_cell(m.omega[k], 12, 1)} "
            f"{zeta_t}  {se_t} ; {ke_t}"
        )
    return "\n".join(lines)


def cmd_modal(args: argparse.Namespace) -> int:
    from ..analysis.kinematics import analyse_all, analyse_state, rigid_model
    from ..analysis.modal import mac, modes

    t = load(args.source)
    _print_warnings(t)
    check_outputs([args.plot], [t.source])
    g = _model_graph(t, args.planets, radii=True)
    full = assemble(g)
    if args.all_gears:
        if args.engage:
            raise _UsageError("give either --engage or --all-gears, not both")
        from ..analysis.kinematics import gear_table

        table = gear_table(analyse_all(build_graph(t)))
        states = [(gear.name, s) for gear in (*table.forward, *table.reverse) for s in gear.states]
        if not states:
            raise _UsageError(f"{t.source} has no gear (no determinate drive state)")
    else:
        states = [(None, tuple(args.engage))]
        r = analyse_state(rigid_model(build_graph(t)), args.engage)
        if not r.is_drive:
            print(
                f"warning: {', '.join(r.engaged) or 'no element engaged'}: a {r.kind} state "
                f"({r.dof} degrees of freedom), not a gear"
                + (f"; its modes include {r.dof} rigid-body motion(s)" if r.dof else "")
                + f"\n    hint: `plantrain modes {args.source}` "
                "lists the gears; `--all-gears` analyses each",
                file=sys.stderr,
            )
    results = []
    for name, state in states:
        results.append((name, modes(full, reduce(full, merge(g, state)))))
        for w in results[-1][1].warnings:  # the modes are still given: not an error
            print(f"warning: {f'gear {name}: ' if name is not None else ''}{w}", file=sys.stderr)
    if args.plot:
        from .plot import plot_mode_shapes

        with replacing(args.plot) as tmp:
            plot_mode_shapes(t, results[0][1], tmp)
    if args.json:
        out = []
        prev = None
        for name, m in results:
            d = _modes_dict(m)
            if name is not None:
                d["gear"] = name
            if prev is not None:
                d["mac_with_previous"] = [
                    [float(x) for x in row] for row in mac(prev.body_shapes, m.body_shapes)
                ]
            prev = m
            out.append(d)
        _emit_json({"gears": out} if args.all_gears else out[0])
        return EXIT_OK
    print(t.title)
    prev = None
    for name, m in results:
        if name is not None:
            print(f"\ngear {name}")
        print(_modes_text(m))
        if prev is not None and args.all_gears:
            best = mac(prev.body_shapes, m.body_shapes).max(axis=0)
            print(
                "MAC with the previous gear's closest mode: " + " ".join(f"{x:.2f}" for x in best)
            )
        prev = m
    if args.plot:
        print(f"mode shapes drawn to {args.plot}")
    return EXIT_OK


def _speed_range(text: str) -> tuple[float, float]:
    raw = text.strip().lower().removesuffix("rpm")
    try:
        lo, hi = (float(x) for x in raw.split(":"))
    except ValueError:
        raise _UsageError(f"--speed '{text}': write LOW:HIGH in rpm, e.g. 0:6000rpm") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise _UsageError(f"--speed '{text}': give finite speeds in rpm, e.g. 0:6000rpm")
    if not 0 <= lo < hi:
        raise _UsageError(f"--speed '{text}': need 0 <= LOW < HIGH")
    return lo, hi


def cmd_campbell(args: argparse.Namespace) -> int:
    from ..analysis.campbell import crossings, mesh_orders, plot_campbell
    from ..analysis.kinematics import analyse_all, analyse_state, gear_table, rigid_model
    from ..analysis.modal import modes

    t = load(args.source)
    _print_warnings(t)
    check_outputs([args.output], [t.source])
    require_radii(t)
    too_much = too_many_harmonics(args.harmonics)
    if too_much is not None:
        raise _UsageError(too_much.message, too_much.hint)
    g = build_graph(t)
    lo_hi = _speed_range(args.speed)
    full = assemble(g)
    rm = rigid_model(g)
    if args.engage:
        chosen = [("state", tuple(args.engage))]
    else:
        table = gear_table(analyse_all(g))
        chosen = [(gear.name, gear.states[0]) for gear in (*table.forward, *table.reverse)]
        if not chosen:
            raise _UsageError(f"{t.source} has no gear (no determinate drive state)")
    meshes = edges_of(g, "mesh")
    report_all = []
    for name, state in chosen:
        r = analyse_state(rm, state)
        if not r.is_drive:
            raise _UsageError(f"{', '.join(r.engaged) or 'no element'} is {r.kind}, not a gear")
        m = modes(full, reduce(full, merge(g, state)), damped=False)
        for w in m.warnings:
            print(f"warning: gear {name}: {w}", file=sys.stderr)
        orders = mesh_orders(meshes, r, args.module)
        freqs = [float(f) for f in m.frequencies_hz]
        found = crossings(orders, freqs, lo_hi, args.harmonics)
        report_all.append((name, r, orders, freqs, found))
    derived = any(o.derived_teeth for _, _, orders, _, _ in report_all for o in orders)
    if args.json:
        _emit_json(
            {
                "speed_range_rpm": list(lo_hi),
                "harmonics": args.harmonics,
                "derived_teeth_module": args.module if derived else None,
                "gears": [
                    {
                        "gear": name,
                        "engaged": list(r.engaged),
                        "frequencies_hz": freqs,
                        "mesh_orders": [
                            {
                                "owner": o.owner,
                                "teeth": o.teeth,
                                "member": o.member,
                                "order": o.order,
                                "derived_teeth": o.derived_teeth,
                            }
                            for o in orders
                        ],
                        "crossings": [c.__dict__ for c in found],
                    }
                    for name, r, orders, freqs, found in report_all
                ],
            }
        )
    else:
        print(t.title)
        if derived:
            print(
                f"tooth counts derived from the base radii with module {args.module * 1e3:g} mm, "
                "20° pressure angle (marked *)"
            )
        for name, r, orders, _freqs, found in report_all:
            print(f"\ngear {name} ({' '.join(r.engaged)}), ratio {r.ratio:.4f}")
            for o in orders:
                star = "*" if o.derived_teeth else ""
                print(
                    f"  mesh {o.owner}: Z={o.teeth}{star} on {o.member}, {o.order:.3f} per input rev"
                )
            if not found:
                print(
                    f"  no crossing within {lo_hi[0]:g}-{lo_hi[1]:g} rpm up to harmonic {args.harmonics}"
                )
            for c in found:
                print(
                    f"  {c.speed_rpm:9.1f} rpm: {c.owner} ×{c.harmonic} meets mode {c.mode} "
                    f"({c.frequency_hz:.1f} Hz)"
                )
    if args.output:
        name, r, orders, freqs, found = report_all[0]
        title = f"{t.title}\ngear {name}: {' '.join(r.engaged)}"
        with replacing(args.output) as tmp:
            plot_campbell(orders, freqs, found, lo_hi, args.harmonics, title, tmp)
        if not args.json:
            print(f"\nCampbell diagram of gear {name} written to {args.output}")
    return EXIT_OK


def cmd_simulate(args: argparse.Namespace) -> int:
    from ..config.scenario import load_scenario
    from ..dynamics.simulate import simulate

    sc, t = load_scenario(args.scenario)
    _print_warnings(t, sc)
    check_outputs([args.output, args.plot], sc.inputs)
    result = simulate(sc, t, progress=not args.quiet)
    if args.output:
        with replacing(args.output) as tmp:
            result.write_csv(tmp)
    if args.plot:
        from .plot import plot_simulation

        with replacing(args.plot) as tmp:
            plot_simulation(t, result, tmp)
    if args.json:
        _emit_json(
            {
                "scenario": args.scenario,
                "phases": [p.__dict__ for p in result.phases],
                "energy": result.energy,
                "stats": result.stats,
                "events": [list(e) for e in result.events if e[1] != "impact"],
            }
        )
        return EXIT_OK
    print(f"{sc.title}\n{t.title}; {sc.duration:g} s, step {sc.step:g} s")
    print(f"{'phase [s]':<15} {'engaged':<14} {'ratio':>8} {'peak in':>9} {'peak out':>9} "
          f"{'shift':>7} {'clutch J':>9} {'jerk':>9}")  # fmt: skip
    for p in result.phases:
        ratio = f"{p.ratio:8.4f}" if p.ratio is not None else f"{'-':>8}"
        shift = f"{p.shift_time:7.3f}" if p.shift_time is not None else f"{'-':>7}"
        print(
            f"{p.start:6.2f}-{p.end:<8.2f} {p.engaged:<14} {ratio} {p.peak_input_rpm:7.1f}rpm "
            f"{p.peak_output_rpm:7.1f}rpm {shift} {p.clutch_energy:9.3g} {p.peak_output_jerk:9.3g}"
        )
    e = result.energy
    print(
        f"energy [J]: source work {e['source_work']:.5g}; stored {e['stored_initial']:.3g} -> "
        f"{e['stored_final']:.3g}; dissipated: damping {e['damping']:.4g}, clutch slip "
        f"{e['clutch_slip']:.4g}, friction {e['friction']:.4g}, drag {e['drag']:.4g}, "
        f"impacts {e['impacts']:.3g}; "
        f"balance error {e['balance_error']:.2g}"
    )
    st = result.stats
    print(f"{st['steps']} steps ({st['steps_tried']} tried), {st['contact_changes']} contact "
          f"changes, {st['events']} logged events, {st['systems']} linear systems, "
          f"{st['wall_s']:.2f} s wall")  # fmt: skip
    for path, what in ((args.output, "samples"), (args.plot, "plot")):
        if path:
            print(f"{what} written to {path}")
    return EXIT_OK


# ------------------------------------------------------------------------------ parser


def _source_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("source", help="a transmission YAML file or a preset name (see `presets`)")


def _engage_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--engage",
        action="append",
        default=[],
        metavar="ID",
        help="engage this clutch or brake (repeat for more)",
    )


def _planets_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--planets",
        choices=["lumped", "individual"],
        default="lumped",
        help="one coordinate for all planets of a set (default) or one per planet",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="plantrain",
        description="Gears, matrices, modes and shift transients of planetary transmissions.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("presets", help="list the shipped transmissions")
    p.set_defaults(func=cmd_presets)

    p = sub.add_parser("validate", help="check a transmission file")
    _source_arg(p)
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser("matrices", help="reduced M, C, K of one clutch state")
    _source_arg(p)
    _engage_arg(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    _planets_arg(p)
    p.set_defaults(func=cmd_matrices)

    p = sub.add_parser("modes", help="every clutch state classified; the gear table")
    _source_arg(p)
    p.add_argument("--all", action="store_true", help="list every clutch state, not just gears")
    p.add_argument(
        "--state",
        action="append",
        metavar="IDS",
        help="analyse only this state (ids separated by commas; repeat for more)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--csv", metavar="FILE", help="write the gear table as CSV")
    p.set_defaults(func=cmd_modes)

    p = sub.add_parser("draw", help="draw the transmission graph of a clutch state")
    _source_arg(p)
    _engage_arg(p)
    p.add_argument(
        "-o", "--output", default="topology.svg", type=_image_path, help="SVG, PNG or PDF file"
    )
    _planets_arg(p)
    p.set_defaults(func=cmd_draw)

    p = sub.add_parser(
        "simulate", help="time simulation of a scenario (shifts, backlash, friction)"
    )
    p.add_argument("scenario", help="a scenario YAML file")
    p.add_argument("-o", "--output", metavar="CSV", help="write t, theta_*, omega_*, engaged")
    p.add_argument("--plot", metavar="FILE", type=_image_path, help="member speeds in rpm")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("modal", help="natural frequencies and mode shapes of a clutch state")
    _source_arg(p)
    _engage_arg(p)
    p.add_argument("--all-gears", action="store_true", help="every gear of the gear table")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--plot", metavar="FILE", type=_image_path, help="draw the mode shapes (first state)"
    )
    _planets_arg(p)
    p.set_defaults(func=cmd_modal)

    p = sub.add_parser("campbell", help="mesh frequencies against natural frequencies")
    _source_arg(p)
    _engage_arg(p)
    p.add_argument("--speed", default="0:6000rpm", help="input speed range LOW:HIGH rpm")
    p.add_argument(
        "--harmonics",
        type=_positive(int, "a whole number"),
        default=3,
        help="mesh harmonics to draw",
    )
    p.add_argument(
        "--module",
        type=_positive(float, "a number"),
        default=1.5e-3,
        help="module [m] used to derive tooth counts where only radii are given (default 1.5e-3)",
    )
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        type=_image_path,
        help="PNG/SVG of the first gear's diagram",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_campbell)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        for issue in exc.issues:
            print("error: " + issue.format(), file=sys.stderr)
        return EXIT_INPUT
    except (TopologyError, ModelError, OutputError, _UsageError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except BrokenPipeError:
        return EXIT_OK
    except OSError as exc:  # a file of the user's that the system refused
        print(f"error: {exc.filename or 'a file'}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_INPUT
    except PlantrainError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INTERNAL
    except Exception as exc:  # an internal error: say so briefly, traceback on request
        if os.environ.get("PLANTRAIN_DEBUG"):
            traceback.print_exc()
        print(
            f"internal error: {type(exc).__name__}: {exc}\n"
            "this is a bug in plantrain; rerun with PLANTRAIN_DEBUG=1 for the traceback",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())

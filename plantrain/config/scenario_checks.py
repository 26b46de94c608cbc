"""The checks of a scenario against the transmission it runs: what is refused (unknown bodies,
elements and meshes, a schedule out of order or past the end, a sample rate that is no whole
number of steps, work that would not end) and what is warned (a run that starts or ends in
a state that is not a gear). Like the transmission's checks they read only the models and
name each field path; the scenario's source map places them."""

from __future__ import annotations

import math

from ..errors import Issue, shorten
from .limits import run_work
from .messages import did_you_mean
from .scenario_schema import Scenario
from .schema import Transmission, Where


def check_scenario(sc: Scenario, t: Transmission) -> list[Issue]:
    """Every error of ``sc`` run on ``t`` (a checked transmission), unplaced, in field order."""
    return [*_reference_issues(sc, t), *_schedule_issues(sc, t), *_run_issues(sc, t)]


def _unknown_body(name: str, path: Where, bodies: list[str]) -> list[Issue]:
    if name in bodies:
        return []
    return [Issue(f"unknown body '{shorten(name)}'", path, hint=did_you_mean(name, bodies))]


def _unknown_element(name: str, path: Where, elements: list[str]) -> list[Issue]:
    if name in elements:
        return []
    hint = did_you_mean(name, elements, otherwise=f"elements: {', '.join(elements)}")
    return [Issue(f"unknown clutch or brake '{shorten(name)}'", path, hint=hint)]


def _reference_issues(sc: Scenario, t: Transmission) -> list[Issue]:
    """The bodies, elements and meshes the scenario names exist in the transmission."""
    bodies, elements, mesh_ids = t.body_ids, t.element_ids, t.mesh_ids
    named: list[tuple[str, Where]] = [
        *((s.body, ("torques", i, "body")) for i, s in enumerate(sc.torques)),
        *((s.body, ("loads", i, "body")) for i, s in enumerate(sc.loads)),
        *((s.body, ("friction", i, "body")) for i, s in enumerate(sc.friction)),
        *((name, ("initial_speeds", name)) for name in sc.initial_speeds),
    ]
    errors = [issue for name, path in named for issue in _unknown_body(name, path, bodies)]
    for i, name in enumerate(sc.initial_engaged):
        errors += _unknown_element(name, ("initial_engaged", i), elements)
    for name in sc.elements:
        errors += _unknown_element(name, ("elements", name), elements)
    for name in sc.backlash:
        if name != "default" and name not in mesh_ids:
            errors.append(
                Issue(
                    f"unknown mesh '{shorten(name)}'",
                    ("backlash", name),
                    hint=did_you_mean(name, mesh_ids, "mesh ids are <set>.<mesh>"),
                )
            )
    return errors


def _schedule_issues(sc: Scenario, t: Transmission) -> list[Issue]:
    """Times that do not decrease and end within the run; elements that exist."""
    errors: list[Issue] = []
    elements = t.element_ids
    last = -math.inf
    for i, ev in enumerate(sc.schedule):
        if ev.time < last:
            errors.append(Issue("schedule times must not decrease", ("schedule", i, "time")))
        if ev.time > sc.duration:
            errors.append(
                Issue(
                    f"after the end of the run ({sc.duration:g} s)",
                    ("schedule", i, "time"),
                    hint="drop the entry or lengthen `duration`",
                )
            )
        last = ev.time
        for kind in ("engage", "release"):
            for j, name in enumerate(getattr(ev, kind)):
                errors += _unknown_element(name, ("schedule", i, kind, j), elements)
    return errors


def _run_issues(sc: Scenario, t: Transmission) -> list[Issue]:
    """Samples that fall on steps, a step shorter than the run, work that ends."""
    errors: list[Issue] = []
    per_sample = 1.0 / (sc.sample_rate * sc.step)
    if per_sample < 1 - 1e-9 or abs(per_sample - round(per_sample)) > 1e-6 * per_sample:
        errors.append(
            Issue(
                f"1/(sample_rate·step) = {per_sample:.6g} is not a whole number of steps",
                ("sample_rate",),
                hint="pick a sample rate that divides 1/step, e.g. 1000 with step 1e-4",
            )
        )
    if sc.step * 2 > sc.duration:
        errors.append(Issue("the step is longer than half the run", ("step",)))
    too_much = run_work(sc.duration, sc.step, sc.sample_rate, len(t.bodies))
    if too_much is not None:
        name, why = too_much
        errors.append(Issue(why.message, (name,), hint=why.hint))
    return errors


def state_warnings(sc: Scenario, t: Transmission) -> list[Issue]:
    """The clutch states a run starts and ends in should be gears: a neutral start or end
    is usually a schedule that engages too little, a locked one a tie-up."""
    # Deferred: the analysis and structure layers import the config layer, not the other way
    # round; at module level this would be an import cycle, and reading any file would load
    # the rigid view. Only a scenario that moves needs it.
    from ..analysis.kinematics import analyse_state, rigid_model
    from ..structure.graph import build_graph

    if not sc.torques and not sc.initial_speeds:
        return []  # nothing moves
    engaged = set(sc.initial_engaged)
    chosen: list[tuple[Where, list[str], str]] = [(("initial_engaged",), sorted(engaged), "starts")]
    if sc.schedule:
        for ev in sc.schedule:
            engaged = (engaged | set(ev.engage)) - set(ev.release)
        chosen.append((("schedule", len(sc.schedule) - 1), sorted(engaged), "ends"))
    rm = rigid_model(build_graph(t))
    out = []
    for path, state, when in chosen:
        r = analyse_state(rm, state)
        if r.is_drive:
            continue
        names = ", ".join(state) or "no element"
        out.append(
            Issue(
                f"the run {when} with {names} engaged: a {r.kind} state, not a gear",
                path,
                hint="check the schedule; `plantrain gears FILE --all` lists every state and "
                "its kind"
                if r.kind == "neutral"
                else "a locked state holds input and output still; the run will stall",
            )
        )
    return out

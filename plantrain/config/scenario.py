"""The scenario file of a time simulation: what drives the transmission, what loads it, and
when its clutches and brakes engage and release.

Same rules as transmission files: SI units, unknown fields are errors, every error names
file, line, column and field. ``docs/simulation.md`` is the reference.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    StrictFloat,
    StrictInt,
    ValidationError,
    model_validator,
)

from ..errors import ConfigError, Issue, shorten
from .io import SourceMap, read_text, read_yaml
from .limits import run_work
from .loading import load, resolve
from .messages import close_matches, did_you_mean, is_number, pydantic_issues
from .schema import Id, NonNegative, Positive, Transmission, require_radii

# a number: YAML's `true` is not 1.0 and a quoted "2.5" is a text; an int is a fine float
Real = Annotated[StrictFloat, Field(allow_inf_nan=False)]


class _Model(BaseModel):
    # every number a scenario gives enters the integration: `.nan` and `.inf` are refused
    model_config = ConfigDict(
        extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False
    )


class ConstantTorque(_Model):
    type: Literal["constant"]
    body: Id
    value: Real = Field(description="torque [N·m]")

    def at(self, t: np.ndarray) -> np.ndarray:
        return np.full_like(t, self.value, dtype=float)


class StepTorque(_Model):
    type: Literal["step"]
    body: Id
    time: NonNegative = Field(description="time of the step [s]")
    before: Real = 0.0
    after: Real

    def at(self, t: np.ndarray) -> np.ndarray:
        return np.where(t < self.time, self.before, self.after).astype(float)


class RampTorque(_Model):
    type: Literal["ramp"]
    body: Id
    start: NonNegative = Field(description="ramp start [s]")
    end: NonNegative = Field(description="ramp end [s]")
    initial: Real = 0.0
    final: Real

    @model_validator(mode="after")
    def _ordered(self) -> RampTorque:
        if self.end <= self.start:
            raise ValueError("`end` must come after `start`")
        return self

    def at(self, t: np.ndarray) -> np.ndarray:
        return np.interp(t, [self.start, self.end], [self.initial, self.final])


class SineTorque(_Model):
    type: Literal["sine"]
    body: Id
    amplitude: Real = Field(description="[N·m]")
    frequency: Positive = Field(description="[Hz]")
    phase: Real = Field(0.0, description="[deg]")
    offset: Real = Field(0.0, description="[N·m]")

    def at(self, t: np.ndarray) -> np.ndarray:
        arg = 2 * np.pi * self.frequency * t + np.radians(self.phase)
        return self.offset + self.amplitude * np.sin(arg)


class TableTorque(_Model):
    """Torque from a CSV file with columns time [s], torque [N·m]; linear in between, held
    constant outside the table."""

    type: Literal["table"]
    body: Id
    file: str
    _times: Any = None
    _values: Any = None

    def at(self, t: np.ndarray) -> np.ndarray:
        return np.interp(t, self._times, self._values)


TorqueSpec = Annotated[
    ConstantTorque | StepTorque | RampTorque | SineTorque | TableTorque,
    Field(discriminator="type"),
]


class ConstantLoad(_Model):
    """A constant torque −torque on the body (a resisting load in forward motion)."""

    type: Literal["constant"]
    body: Id
    torque: Real


class ViscousLoad(_Model):
    type: Literal["viscous"]
    body: Id
    coefficient: NonNegative = Field(description="[N·m·s/rad]")


class VehicleLoad(_Model):
    """A vehicle seen from the body it is driven by: its inertia, rolling resistance (a
    Coulomb torque) and aerodynamic drag aero·ω·|ω|, all referred to that body."""

    type: Literal["vehicle"]
    body: Id
    inertia: Positive = Field(description="vehicle inertia referred to the body [kg·m²]")
    rolling: NonNegative = Field(0.0, description="rolling resistance torque [N·m]")
    aero: NonNegative = Field(0.0, description="drag coefficient [N·m·s²/rad²]")


LoadSpec = Annotated[ConstantLoad | ViscousLoad | VehicleLoad, Field(discriminator="type")]


class Friction(_Model):
    """Bearing and gearhead friction of one body (the paper's eqs. 15–16): a Coulomb torque
    that holds the body up to ``static`` and opposes its motion with ``static`` once it
    slips, plus a viscous torque ``viscous``·ω."""

    body: Id
    static: NonNegative = Field(description="static (= sliding) Coulomb torque T_s [N·m]")
    viscous: NonNegative = Field(0.0, description="k_v [N·m·s/rad]")


class ElementModel(_Model):
    """How a clutch or brake behaves when the schedule engages or releases it."""

    model: Literal["ideal", "friction"] = "ideal"
    capacity: Positive | None = Field(
        None, description="friction: clamp force × effective radius × faces [N·m] at full apply"
    )
    mu: Positive = Field(1.0, description="friction coefficient (capacity is multiplied by it)")
    fill_time: NonNegative = Field(0.0, description="apply ramp from 0 to full capacity [s]")
    release_time: NonNegative = Field(0.0, description="ramp from capacity to 0 on release [s]")

    @model_validator(mode="after")
    def _capacity(self) -> ElementModel:
        if self.model == "friction" and self.capacity is None:
            raise ValueError("a friction element needs `capacity` [N·m]")
        return self


class ScheduleEvent(_Model):
    time: NonNegative = Field(description="[s]")
    engage: list[Id] = Field(default_factory=list)
    release: list[Id] = Field(default_factory=list)


class Scenario(_Model):
    title: str
    notes: str | list[str] | None = None
    transmission: str = Field(description="a transmission YAML (relative to this file) or preset")
    duration: Positive = Field(description="[s]")
    sample_rate: Positive = Field(1000.0, description="output samples per second [Hz]")
    step: Positive = Field(1.0e-4, description="integrator base step [s]")
    event_resolution: Annotated[StrictInt, Field(ge=1, le=30)] = Field(
        10, description="events are located to step / 2^event_resolution"
    )
    contact_refinement: Annotated[StrictInt, Field(ge=0, le=30)] = Field(
        4, description="steps near a mesh separation are cut to step / 2^contact_refinement"
    )
    initial_engaged: list[Id] = Field(default_factory=list)
    initial_speeds: dict[Id, Real] = Field(
        default_factory=dict,
        description="body -> speed [rad/s]; the input alone fills the others kinematically",
    )
    torques: list[TorqueSpec] = Field(default_factory=list)
    loads: list[LoadSpec] = Field(default_factory=list)
    friction: list[Friction] = Field(default_factory=list)
    backlash: dict[str, NonNegative] = Field(
        default_factory=dict,
        description="mesh id (or `default`) -> half dead band b [m], overriding the transmission",
    )
    elements: dict[Id, ElementModel] = Field(default_factory=dict)
    schedule: list[ScheduleEvent] = Field(default_factory=list)

    _warnings: list[Issue] = PrivateAttr(default_factory=list)
    _inputs: list[str] = PrivateAttr(default_factory=list)

    @property
    def warnings(self) -> list[Issue]:
        """Oddities of the scenario itself (the transmission keeps its own)."""
        return list(self._warnings)

    @property
    def inputs(self) -> list[str]:
        """Every file read to build this scenario: itself, its transmission, its tables."""
        return list(self._inputs)


def parse_scenario(data: Any, smap: SourceMap) -> tuple[Scenario, Transmission]:
    """Validate a scenario and load the transmission it names."""
    if not isinstance(data, dict):
        raise ConfigError([smap.issue("a scenario file is a mapping of fields", ())])
    if "transmission" not in data and ("bodies" in data or "planetary_sets" in data):
        raise ConfigError(
            [
                smap.issue(
                    "this is a transmission, not a scenario",
                    (),
                    "a scenario names it (`transmission: file.yaml`) and gives the duration, "
                    "torques and schedule; see docs/simulation.md or configs/paper_section4.yaml",
                )
            ]
        )
    try:
        sc = Scenario.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(pydantic_issues(exc, data, smap, Scenario)) from None
    here = Path(smap.file).parent
    ref = sc.transmission
    target = here / ref if (here / ref).exists() else ref
    try:
        t = load(resolve(target))
    except ConfigError as exc:
        raise ConfigError(
            [
                smap.issue(
                    f"the transmission it names has errors ({len(exc.issues)})", ("transmission",)
                )
            ]
            + exc.issues
        ) from None

    require_radii(t)
    errors: list[Issue] = []
    bodies = t.body_ids
    elements = t.element_ids

    def ref_body(name: str, path) -> None:
        if name not in bodies:
            errors.append(smap.issue(f"unknown body '{name}'", path, did_you_mean(name, bodies)))

    def ref_element(name: str, path) -> None:
        if name not in elements:
            close = close_matches(name, elements)
            hint = f"did you mean {close}?" if close else f"elements: {', '.join(elements)}"
            errors.append(smap.issue(f"unknown clutch or brake '{name}'", path, hint))

    for i, spec in enumerate(sc.torques):
        ref_body(spec.body, ("torques", i, "body"))
    for i, spec in enumerate(sc.loads):
        ref_body(spec.body, ("loads", i, "body"))
    for i, spec in enumerate(sc.friction):
        ref_body(spec.body, ("friction", i, "body"))
    for name in sc.initial_speeds:
        ref_body(name, ("initial_speeds", name))
    for i, name in enumerate(sc.initial_engaged):
        ref_element(name, ("initial_engaged", i))
    for name in sc.elements:
        ref_element(name, ("elements", name))
    mesh_ids = _mesh_ids(t)
    for name in sc.backlash:
        if name != "default" and name not in mesh_ids:
            errors.append(
                smap.issue(
                    f"unknown mesh '{name}'",
                    ("backlash", name),
                    did_you_mean(name, mesh_ids, "mesh ids are <set>.<mesh>"),
                )
            )
    last = -math.inf
    for i, ev in enumerate(sc.schedule):
        if ev.time < last:
            errors.append(smap.issue("schedule times must not decrease", ("schedule", i, "time")))
        if ev.time > sc.duration:
            errors.append(
                smap.issue(
                    f"after the end of the run ({sc.duration:g} s)",
                    ("schedule", i, "time"),
                    "drop the entry or lengthen `duration`",
                )
            )
        last = ev.time
        for kind in ("engage", "release"):
            for j, name in enumerate(getattr(ev, kind)):
                ref_element(name, ("schedule", i, kind, j))
    per_sample = 1.0 / (sc.sample_rate * sc.step)
    if per_sample < 1 - 1e-9 or abs(per_sample - round(per_sample)) > 1e-6 * per_sample:
        errors.append(
            smap.issue(
                f"1/(sample_rate·step) = {per_sample:.6g} is not a whole number of steps",
                ("sample_rate",),
                "pick a sample rate that divides 1/step, e.g. 1000 with step 1e-4",
            )
        )
    if sc.step * 2 > sc.duration:
        errors.append(smap.issue("the step is longer than half the run", ("step",)))
    too_much = run_work(sc.duration, sc.step, sc.sample_rate, len(t.bodies))
    if too_much is not None:
        name, why = too_much
        errors.append(smap.issue(why.message, (name,), why.hint))
    tables = []
    for i, spec in enumerate(sc.torques):
        if isinstance(spec, TableTorque):
            errors += _load_table(spec, here, smap, ("torques", i, "file"))
            tables.append(str(here / spec.file))
    if errors:
        raise ConfigError(errors)
    sc._inputs = [smap.file, t.source, *tables]
    sc._warnings = _state_warnings(sc, t, smap)
    return sc, t


def _state_warnings(sc: Scenario, t: Transmission, smap: SourceMap) -> list[Issue]:
    """The clutch states a run starts and ends in should be gears: a neutral start or end
    is usually a schedule that engages too little, a locked one a tie-up."""
    from ..analysis.kinematics import analyse_state, rigid_model
    from ..structure.graph import build_graph

    if not sc.torques and not sc.initial_speeds:
        return []  # nothing moves
    engaged = set(sc.initial_engaged)
    chosen = [(("initial_engaged",), sorted(engaged), "starts")]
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
            smap.issue(
                f"the run {when} with {names} engaged: a {r.kind} state, not a gear",
                path,
                "check the schedule; `plantrain modes FILE --all` lists every state and its kind"
                if r.kind == "neutral"
                else "a locked state holds input and output still; the run will stall",
            )
        )
    return out


def _mesh_ids(t: Transmission) -> list[str]:
    ids = [f"{ps.id}.{name}" for ps in t.planetary_sets for name in ps.mesh_layout]
    return ids + [gp.id for gp in t.gear_pairs]


def _load_table(spec: TableTorque, here: Path, smap: SourceMap, path) -> list[Issue]:
    """Read a torque table: every problem is located at its own line of the CSV."""
    file = here / spec.file
    try:
        text = read_text(file, "torque table")
    except ConfigError as exc:
        return [smap.issue(f"cannot use the torque table '{file}'", path)] + exc.issues
    rows = [
        (n, r)
        for n, r in enumerate(csv.reader(text.splitlines()), 1)
        if r and r[0].strip() and not r[0].lstrip().startswith("#")
    ]
    if rows and not is_number(rows[0][1][0]):
        rows = rows[1:]  # a header
    times, values = [], []
    for n, row in rows:
        cells = [c.strip() for c in row]
        if len(cells) < 2:
            return [_table_issue(file, n, 1, "a row needs two cells: time, torque")]
        for k, cell in enumerate(cells[:2]):
            column = len(",".join(row[:k])) + (1 if k else 0) + 1
            what = ("time [s]", "torque [N·m]")[k]
            if not is_number(cell):
                return [_table_issue(file, n, column, f"{shorten(repr(cell))} is not a {what}")]
            if not math.isfinite(float(cell)):
                return [_table_issue(file, n, column, f"{what} {cell!r} is not finite")]
        times.append(float(cells[0]))
        values.append(float(cells[1]))
        if len(times) > 1 and times[-1] <= times[-2]:
            return [_table_issue(file, n, 1, "times must rise from row to row")]
    if len(times) < 2:
        return [smap.issue(f"'{file}': need two or more rows with rising times", path)]
    spec._times, spec._values = np.array(times), np.array(values)
    return []


def _table_issue(file: Path, line: int, column: int, message: str) -> Issue:
    return Issue(
        message, (), str(file), line, column, "columns: time [s], torque [N·m]; finite numbers"
    )


def load_scenario(path: str | Path) -> tuple[Scenario, Transmission]:
    """Read a scenario file and the transmission it names."""
    from . import presets

    if not Path(path).exists() and presets.path(str(path)) is not None:
        raise ConfigError(
            [
                Issue(
                    f"'{path}' is a transmission preset, not a scenario",
                    (),
                    str(path),
                    hint="simulate runs a scenario file that names the transmission "
                    f"(`transmission: {path}`) and gives torques and a schedule; "
                    "see configs/ev_mst_upshifts.yaml and docs/simulation.md",
                )
            ]
        )
    data, smap = read_yaml(path)
    return parse_scenario(data, smap)


__all__ = ["Scenario", "load_scenario", "parse_scenario"]

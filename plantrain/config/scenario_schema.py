"""The scenario file of a time simulation, its fields: what drives the transmission, what
loads it, and when its clutches and brakes engage and release.

Same rules as transmission files: SI units, unknown fields are errors, numbers are finite.
``docs/simulation.md`` is the reference for every field; :mod:`plantrain.config.scenario_checks`
holds what is refused and warned beyond the field types, :mod:`plantrain.config.scenario`
the reading of a file.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    StrictInt,
    model_validator,
)

from ..errors import Issue
from .schema import Id, NonNegative, Positive, Real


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

"""A simulation scenario bound to its drivetrain: what :func:`plantrain.load_scenario` gives.

>>> import plantrain as pt
>>> sc = pt.load_scenario("configs/paper_section4.yaml")  # doctest: +SKIP
>>> run = sc.simulate(t_span=(0.0, 1.0))                   # doctest: +SKIP
>>> later = sc.simulate(t_span=(1.0, 2.0), initial=run.snapshot(1.0))  # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from .config.scenario import Scenario as ScenarioData
from .drivetrain import Drivetrain
from .errors import Issue
from .state import State

if TYPE_CHECKING:
    from .dynamics import SimulationResult, Snapshot


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario (``data``: torques, loads, schedule, settings) and the validated
    drivetrain it names. Immutable; it can be simulated any number of times."""

    data: ScenarioData
    drivetrain: Drivetrain

    @property
    def title(self) -> str:
        return self.data.title

    @property
    def duration(self) -> float:
        return self.data.duration

    @property
    def warnings(self) -> tuple[Issue, ...]:
        """Oddities of the scenario itself (the drivetrain keeps its own)."""
        return tuple(self.data.warnings)

    @property
    def inputs(self) -> tuple[str, ...]:
        """Every file read to build it: itself, its transmission, its tables."""
        return tuple(self.data.inputs)

    def __repr__(self) -> str:
        return (
            f"<Scenario {self.title!r}: {self.duration:g} s on {self.drivetrain.title!r}, "
            f"{len(self.data.schedule)} scheduled events>"
        )

    def simulate(
        self,
        *,
        t_span: tuple[float, float] | None = None,
        initial: Snapshot | State | None = None,
        progress: bool = False,
    ) -> SimulationResult:
        """Run it: see :func:`simulate`."""
        return simulate(self, t_span=t_span, initial=initial, progress=progress)


def load_scenario(source: str | Path) -> Scenario:
    """Read and validate a scenario file; the transmission it names is resolved relative to it
    and validated too."""
    from .config.scenario import load_scenario as read

    data, transmission = read(source)
    return Scenario(data, Drivetrain(transmission))


def simulate(
    scenario: Scenario,
    *,
    t_span: tuple[float, float] | None = None,
    initial: Snapshot | State | None = None,
    progress: bool = False,
) -> SimulationResult:
    """The shift transient of ``scenario``: over its whole duration, or over ``t_span`` (t0,
    t1) [s] of it; from rest in its initial state, or from ``initial``: a
    :class:`~plantrain.dynamics.Snapshot` of a run (angles, speeds, locks), or a clutch
    :class:`State` (those elements engaged, speeds from the scenario)."""
    from .dynamics import simulate as run

    data = scenario.data
    if isinstance(initial, State):
        data = data.model_copy(update={"initial_engaged": list(initial.engaged)})
        initial = None
    t = scenario.drivetrain.transmission
    return run(data, t, t_span=t_span, initial=initial, progress=progress)

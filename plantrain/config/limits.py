"""Up-front estimates of the work a request asks for, so that a typo (``duration: 1e7``,
``--harmonics 1000000000``) is refused with a hint instead of running for a day or
exhausting memory.

The bounds are far above what real studies need; each refusal says how to ask for what
was most likely meant.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from .naming import planet_counts

if TYPE_CHECKING:
    from .schema import Transmission

#: time steps in one simulation: about 250 000 steps/s on one core, so 50 million steps is
#: a few minutes (a 1000 s drive cycle at the default 0.1 ms step is 10 million)
MAX_STEPS = 50_000_000
#: memory for the samples a run keeps (time, angles and speeds of every coordinate)
MAX_SAMPLE_BYTES = 2 * 2**30
#: coordinates of a model with one coordinate per planet: dense n×n matrices and their
#: eigenproblem cost n² memory and n³ time
MAX_COORDINATES = 3000
#: mesh harmonics of a Campbell diagram: beyond the first few they carry little excitation
MAX_HARMONICS = 100


@dataclass(frozen=True)
class TooMuchWork:
    """Why a request is refused, and what to ask instead."""

    message: str
    hint: str


def run_work(
    duration: float, step: float, sample_rate: float, n_coordinates: int
) -> tuple[str, TooMuchWork] | None:
    """The field (``step`` or ``sample_rate``) of a scenario that asks for too much, if any."""
    steps = duration / step
    if steps > MAX_STEPS:
        return "step", TooMuchWork(
            f"{duration:g} s at a step of {step:g} s is {steps:.3g} steps, more than "
            f"{MAX_STEPS:.3g} (hours of computing)",
            "check the units: `duration` and `step` are in seconds; the default step 1e-4 s "
            "resolves the mesh modes",
        )
    columns = 1 + 2 * n_coordinates
    samples = duration * sample_rate
    size = samples * columns * 8
    if size > MAX_SAMPLE_BYTES:
        return "sample_rate", TooMuchWork(
            f"{samples:.3g} samples of {columns} columns need {size / 2**30:.3g} GiB, more "
            f"than {MAX_SAMPLE_BYTES / 2**30:g} GiB",
            "lower `sample_rate` (samples per second of output), or split the run",
        )
    return None


def individual_planet_coordinates(t: Transmission) -> int:
    """Bodies of the model with one coordinate per planet (each planet body counted n times)."""
    return len(t.bodies) + sum(n - 1 for n in planet_counts(t).values())


def too_many_coordinates(t: Transmission) -> TooMuchWork | None:
    """Refuse ``--planets individual`` where it would build an enormous model."""
    n = individual_planet_coordinates(t)
    if n <= MAX_COORDINATES:
        return None
    return TooMuchWork(
        f"one coordinate per planet gives {n} coordinates, more than {MAX_COORDINATES}",
        "equal planets move alike in every mode that matters for the gears; "
        "use `--planets lumped` (the default), or fewer planets",
    )


def too_many_harmonics(n: int) -> TooMuchWork | None:
    if n <= MAX_HARMONICS:
        return None
    return TooMuchWork(
        f"--harmonics {n}: more than {MAX_HARMONICS} mesh harmonics",
        "the first three or four harmonics carry almost all the mesh excitation; "
        "e.g. --harmonics 4",
    )

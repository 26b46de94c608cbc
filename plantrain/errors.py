"""Exceptions raised by plantrain.

Every error a user can cause by what they wrote is a :class:`ConfigError`: a list of
:class:`Issue` objects, each naming the file, line, column, field path and a hint, so
the command line can print them all at once without a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass


class PlantrainError(Exception):
    """Base class of every error plantrain raises on purpose."""


@dataclass(frozen=True)
class Issue:
    """One problem found in a user's file."""

    message: str
    path: tuple[str | int, ...] = ()
    file: str | None = None
    line: int | None = None
    column: int | None = None
    hint: str | None = None

    @property
    def field(self) -> str:
        """The field path in dotted form, e.g. ``bodies[3].inertia``."""
        out = ""
        for part in self.path:
            if isinstance(part, int):
                out += f"[{part}]"
            else:
                out += ("." if out else "") + str(part)
        return out or "(top level)"

    def format(self) -> str:
        where = self.file or "<input>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        text = f"{where}: {self.field}: {self.message}"
        if self.hint:
            text += f"\n    hint: {self.hint}"
        return text


class ConfigError(PlantrainError):
    """A transmission or scenario file that cannot be used, with every issue found."""

    def __init__(self, issues: list[Issue]):
        self.issues = list(issues)
        super().__init__("\n".join(i.format() for i in self.issues))


class TopologyError(PlantrainError):
    """A clutch state or graph that the requested analysis cannot handle."""


class ModelError(PlantrainError):
    """A valid file that cannot be run as asked: the run grew non-finite (an unstable
    model), or the work it asks for is too large. The command line exits 2: the user's
    input, not plantrain, has to change."""


class SolverError(PlantrainError):
    """A numerical solve that failed."""

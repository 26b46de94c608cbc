"""Time simulation: the model of a scenario, the run through its events, the result.

``simulate(scenario, transmission)`` is the entry point; ``reference`` holds an independent
integrator (scipy's ``solve_ivp``) of the same model, to check it.
"""

from .model import Model, build_model
from .results import Phase, SimulationResult
from .simulate import simulate, simulate_model
from .start import Snapshot

__all__ = [
    "Model",
    "Phase",
    "SimulationResult",
    "Snapshot",
    "build_model",
    "simulate",
    "simulate_model",
]

"""plantrain: a graph-based topology engine for planetary transmissions.

import plantrain as pt
t = pt.load("ev-mst")                       # a preset name or a YAML path
g = pt.build_graph(t)
sys = pt.reduced_system(g, ["C_ru1", "C_ro1"])
sys.M, sys.C, sys.K, sys.coordinates, sys.T
"""

from .config.loading import load, loads
from .config.schema import Transmission
from .errors import ConfigError, PlantrainError, SolverError, TopologyError
from .structure.assembly import FullSystem, ReducedSystem, assemble, reduce, reduced_system
from .structure.graph import build_graph
from .structure.topology import Topology, merge, states

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "FullSystem",
    "PlantrainError",
    "ReducedSystem",
    "SolverError",
    "Topology",
    "TopologyError",
    "Transmission",
    "assemble",
    "build_graph",
    "load",
    "loads",
    "merge",
    "reduce",
    "reduced_system",
    "states",
]

"""The structure of a transmission: its graph, the merged coordinates of a clutch state, and the
matrices assembled over them (pure functions of the validated transmission)."""

from .assembly import FullSystem, ReducedSystem, assemble, reduce, reduced_system
from .graph import build_graph, edges_of
from .topology import Topology, merge, states

__all__ = [
    "FullSystem",
    "ReducedSystem",
    "Topology",
    "assemble",
    "build_graph",
    "edges_of",
    "merge",
    "reduce",
    "reduced_system",
    "states",
]

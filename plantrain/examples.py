"""Small example transmissions built in code: the plain data of a transmission file.

Each builder returns the ``dict`` a YAML file would hold (ready for ``yaml.safe_dump`` or
:meth:`plantrain.Drivetrain.from_dict`), with every value a parameter, so a test or a study
states only what it varies instead of copying YAML text. :func:`drivetrain` gives the
validated :class:`~plantrain.Drivetrain` of a builder's data.

>>> from plantrain import examples
>>> dt = examples.drivetrain(examples.simple_set, brakes=["r"])
>>> dt.title, dt.elements, dt.state(["B_r"]).ratio_exact   # 1 + 72/30
('one simple set', ('B_r',), Fraction(17, 5))
>>> examples.two_inertias(stiffness=1.0e4)["shafts"]
[{'id': 'k', 'between': ['a', 'b'], 'stiffness': 10000.0}]
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, ParamSpec

if TYPE_CHECKING:
    from .drivetrain import Drivetrain

P = ParamSpec("P")

CITATION = "plantrain.examples"
SIMPLE_INERTIAS = {"s": 1.0e-4, "p": 2.0e-5, "c": 3.0e-3, "r": 1.2e-2}
SIMPLE_TEETH = {"sun": 30, "planet": 21, "ring": 72}
SIMPLE_KINDS = {"s": "sun", "p": "planet", "c": "carrier", "r": "ring"}


def drivetrain(
    builder: Callable[P, dict[str, Any]], /, *args: P.args, **kwargs: P.kwargs
) -> Drivetrain:
    """The validated drivetrain of ``builder(*args, **kwargs)``, its source named after the
    builder (so a ConfigError says which example was given a bad value).

    >>> from plantrain import examples
    >>> examples.drivetrain(examples.two_inertias, 0.02, 0.05, clutch=False).source
    'examples.two_inertias'
    """
    from .drivetrain import Drivetrain

    return Drivetrain.from_dict(builder(*args, **kwargs), source=f"examples.{builder.__name__}")


def _shaft(sid: str, a: str, b: str, stiffness: float, damping: float | None) -> dict[str, Any]:
    out: dict[str, Any] = {"id": sid, "between": [a, b], "stiffness": float(stiffness)}
    if damping is not None:
        out["damping"] = float(damping)
    return out


def two_inertias(
    i1: float = 0.02,
    i2: float = 0.05,
    *,
    clutch: bool = True,
    stiffness: float | None = None,
    damping: float | None = None,
    shafts: Iterable[Mapping[str, Any]] = (),
    kinds: tuple[str, str] = ("shaft", "shaft"),
    title: str = "two inertias",
) -> dict[str, Any]:
    """Bodies ``a`` (input, inertia ``i1``) and ``b`` (output, ``i2``); an ideal clutch ``C``
    between them unless ``clutch=False``; a torsion shaft ``k`` between them when a
    ``stiffness`` is given (``damping`` with it); ``shafts`` are added as given (e.g. springs
    to ``ground``). The closed forms: μ = i1·i2/(i1 + i2), ω² = k/μ.

    >>> from plantrain import examples
    >>> dt = examples.drivetrain(examples.two_inertias, stiffness=1.0e4, clutch=False)
    >>> m = dt.state([]).modes()
    >>> m.rigid_body_modes, round(float(m.omega[0]) ** 2)   # k·(1/i1 + 1/i2)
    (1, 700000)
    """
    out: dict[str, Any] = {
        "title": title,
        "citation": CITATION,
        "input": "a",
        "output": "b",
        "bodies": [
            {"id": "a", "kind": kinds[0], "inertia": float(i1)},
            {"id": "b", "kind": kinds[1], "inertia": float(i2)},
        ],
    }
    springs = [_shaft("k", "a", "b", stiffness, damping)] if stiffness is not None else []
    springs += [dict(s) for s in shafts]
    if springs:
        out["shafts"] = springs
    if clutch:
        out["clutches"] = [{"id": "C", "between": ["a", "b"]}]
    return out


def chain(
    inertias: Sequence[float],
    stiffnesses: Sequence[float],
    dampings: Sequence[float] | None = None,
    *,
    grounded: bool = True,
    title: str = "chain of inertias",
) -> dict[str, Any]:
    """Bodies ``A``, ``B``, … (kind ``other``) in a row on shafts ``k1``, ``k2``, ….

    ``grounded``: a body ``G`` (inertia 1, held by brake ``BG``) starts the row, so ``k1``
    joins G and A and there is one shaft per inertia; otherwise the row is free and there is
    one shaft fewer than inertias. Input is the first body, output the last.

    >>> from plantrain import examples
    >>> dt = examples.drivetrain(examples.chain, [2.0e-3], [4.0e5])
    >>> round(float(dt.state(["BG"]).modes().omega[0]), 6)   # √(k/I)
    14142.135624
    """
    names = [chr(ord("A") + k) for k in range(len(inertias))]
    nodes = (["G"] if grounded else []) + names
    if len(stiffnesses) != len(nodes) - 1:
        raise ValueError(f"{len(nodes)} bodies in a row need {len(nodes) - 1} stiffnesses")
    damp: Sequence[float | None] = dampings if dampings is not None else [None] * len(stiffnesses)
    bodies = [{"id": n, "kind": "other", "inertia": float(i)} for n, i in zip(names, inertias)]
    out: dict[str, Any] = {
        "title": title,
        "citation": CITATION,
        "input": nodes[0],
        "output": nodes[-1],
        "bodies": ([{"id": "G", "kind": "other", "inertia": 1.0}] if grounded else []) + bodies,
        "shafts": [
            _shaft(f"k{n + 1}", a, b, k, c)
            for n, (a, b, k, c) in enumerate(zip(nodes, nodes[1:], stiffnesses, damp))
        ],
    }
    if grounded:
        out["brakes"] = [{"id": "BG", "body": "G"}]
    return out


def simple_set(
    input: str = "s",
    output: str = "c",
    *,
    brakes: Iterable[str | Mapping[str, Any]] = (),
    clutches: Iterable[tuple[str, str] | Mapping[str, Any]] = (),
    teeth: Mapping[str, int] | None = None,
    module: float = 2.0e-3,
    radii: Mapping[str, float] | None = None,
    planets: int = 3,
    inertias: Mapping[str, float] | None = None,
    sun_planet: Mapping[str, float] | None = None,
    ring_planet: Mapping[str, float] | None = None,
    shafts: Iterable[Mapping[str, Any]] = (),
    set_id: str = "S",
    title: str = "one simple set",
) -> dict[str, Any]:
    """One simple planetary set: sun ``s``, planet ``p``, carrier ``c``, ring ``r``.

    Sizes: ``teeth`` (role → count, default sun 30, planet 21, ring 72) with ``module`` [m],
    or ``radii`` (role → base radius [m]) instead. A brake ``B_<body>`` per body in
    ``brakes``, a clutch ``K_<a><b>`` per pair in ``clutches`` (an entry given as a mapping
    is taken as written: ``{"id": "B", "body": "r"}``); ``inertias`` override the defaults
    per body id, and a new id is a shaft (e.g. ``{"in": 2e-3}``, joined by ``shafts``); the
    meshes' properties default to a stiffness of 3e8 N/m, the ring's to the sun's. Willis:
    z_s·ω_s + z_r·ω_r = (z_s + z_r)·ω_c.

    >>> from plantrain import examples
    >>> dt = examples.drivetrain(examples.simple_set, "s", "r", brakes=["c"])
    >>> dt.state(["B_c"]).ratio_exact   # −z_r/z_s
    Fraction(-12, 5)
    """
    if teeth is not None and radii is not None:
        raise ValueError("give teeth or radii, not both")
    masses = {**SIMPLE_INERTIAS, **(inertias or {})}
    mesh = dict(sun_planet) if sun_planet is not None else {"stiffness": 3.0e8}
    group: dict[str, Any] = {
        "id": set_id,
        "carrier": "c",
        "members": {"sun": "s", "planet": "p", "ring": "r"},
        "planets": planets,
    }
    if radii is not None:
        group["radii"] = {role: float(r) for role, r in radii.items()}
    else:
        group["teeth"] = dict(teeth if teeth is not None else SIMPLE_TEETH)
        group["module"] = float(module)
    group["meshes"] = {
        "sun_planet": mesh,
        "ring_planet": dict(ring_planet) if ring_planet is not None else dict(mesh),
    }
    out: dict[str, Any] = {
        "title": title,
        "citation": CITATION,
        "input": input,
        "output": output,
        "bodies": [
            {"id": b, "kind": SIMPLE_KINDS.get(b, "shaft"), "inertia": float(i)}
            for b, i in masses.items()
        ],
        "planetary_sets": [group],
    }
    springs = [dict(s) for s in shafts]
    if springs:
        out["shafts"] = springs
    joins = [dict(c) if isinstance(c, Mapping) else _clutch(*c) for c in clutches]
    if joins:
        out["clutches"] = joins
    held = [dict(b) if isinstance(b, Mapping) else {"id": f"B_{b}", "body": b} for b in brakes]
    if held:
        out["brakes"] = held
    return out


def _clutch(a: str, b: str) -> dict[str, Any]:
    return {"id": f"K_{a}{b}", "between": [a, b]}

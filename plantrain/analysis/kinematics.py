"""The rigid view: which clutch states are gears, their ratios, speeds, slips and torques.

With every mesh, shaft and link rigid, a clutch state leaves the reduced coordinates free
only along the null space of the mesh constraints A = R·T (R with tooth counts where they
are given, so exact in integers). The motions with no element engaged (the base) are found
once per transmission; a state's engaged elements then add one row each over those few base
motions, so a state costs a k × d0 problem whatever the size of the transmission (with teeth,
solved in integers for the class and the exact ratio). ``docs/kinematics.md`` defines the
state classes:

- ``tie-up``: the input cannot turn;
- ``output-held``: the input turns, the output is held;
- ``drive``: the input turns and fixes the output speed (finite, non-zero ratio);
- ``neutral``: the input turns but leaves the output speed open.

Torques come from rigid equilibrium with a unit input torque: the constraint forces λ and
the load torque solve Aᵀλ + τ = 0 over every body; extra engaged elements that leave λ
non-unique make a drive statically indeterminate (the minimum-norm λ is reported).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

import networkx as nx
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ..config.schema import GROUND, Transmission
from ..structure.assembly import incidence_matrix, mesh_row
from ..structure.graph import MeshEdge, coordinates_of, edges_of
from ..structure.topology import _check_engaged, element_ids, merge, states
from .linalg import null_space

Kind = Literal["drive", "neutral", "tie-up", "output-held"]
_TOL = 1e-9


@dataclass(frozen=True)
class StateResult:
    """Everything the rigid view says about one clutch state.

    Speeds and slips are relative to the input speed (ω/ω_in); torques and mesh forces are
    for a unit input torque [N·m], in N·m and N. ``None`` marks a value the state leaves open.
    """

    engaged: tuple[str, ...]
    kind: Kind
    dof: int
    ratio: float | None = None
    ratio_exact: Fraction | None = None
    idle: tuple[str, ...] = ()
    indeterminate: bool = False
    redundancy: int = 0
    speeds: dict[str, float | None] = field(default_factory=dict)
    slips: dict[str, float | None] = field(default_factory=dict)
    output_torque: float | None = None
    reactions: dict[str, float] = field(default_factory=dict)
    housing_torque: float | None = None
    shaft_torques: dict[str, float] = field(default_factory=dict)
    mesh_forces: dict[str, float | None] = field(default_factory=dict)

    @property
    def is_drive(self) -> bool:
        return self.kind == "drive"


# ------------------------------------------------------------------------- rigid model
#
# A clutch state's motions are the base motions (links and rigid shafts merged, mesh
# constraints imposed), restricted by its engaged elements: θ_a = θ_b for a clutch, θ = 0 for
# a brake. The base is the same for every state, so its null space is found once; a state
# then needs only the null space of its k element rows over the d0 base motions (k × d0),
# in floats for the classes and speeds, in fractions for the exact ratio. The equilibrium
# splits the same way (see _equilibrium). docs/kinematics.md, "Cost", says what this buys.


@dataclass(frozen=True)
class _Element:
    id: str
    kind: str  # "clutch" or "brake"
    a: str
    b: str  # GROUND for a brake


@dataclass(frozen=True)
class RigidModel:
    """What the rigid view needs from a graph, computed once for all its states."""

    graph: nx.MultiGraph
    full: tuple[str, ...]
    input: str
    output: str
    meshes: tuple[MeshEdge, ...]
    kin_rows: np.ndarray  # mesh rows with teeth where given (for speeds)
    force_rows: np.ndarray  # mesh rows with radii (for forces), or teeth if no radii
    has_radii: bool
    exact: bool  # every mesh has tooth counts
    shaft_rows: np.ndarray
    shaft_ids: tuple[str, ...]
    element_ids: tuple[str, ...]  # clutches, then brakes, in file order
    elements: dict[str, _Element]
    # the base: links and rigid shafts merged, no element engaged
    group_of: dict[str, int]  # base coordinate of each full one; -1 where the base holds it
    base_dof: int  # d0
    basis: np.ndarray  # (n0 + 1) × d0, orthonormal base motions; last row 0 (index -1: held)
    element_rows: dict[str, np.ndarray]  # the d0-row each engaged element adds
    # with teeth: each element's row in integers (scaled: a row's scale does not change what
    # it constrains), and the input's and output's as (integers, the factor they carry)
    exact_rows: dict[str, list[int]] | None
    exact_io: tuple[tuple[list[int], Fraction], tuple[list[int], Fraction]] | None
    # the equilibrium: base rows A_b = [mesh forces; shafts; links] over the full coordinates
    motion: np.ndarray  # nf × d0, orthonormal basis of the base motions (null space of A_b)
    unit_solutions: dict[str, np.ndarray]  # body -> λ_b with A_bᵀλ_b = e_body − P·P[body]ᵀ
    base_row_sums: np.ndarray
    base_redundancy: int  # rows of A_b beyond its rank


def rigid_model(g: nx.MultiGraph) -> RigidModel:
    """The rigid view's model of a graph: its rows and the base motions, once for all states."""
    names = coordinates_of(g)
    index = {n: i for i, n in enumerate(names)}
    meshes = tuple(edges_of(g, "mesh"))
    has_radii = all(m.r_a is not None and m.r_b is not None for m in meshes)
    kin = np.array([mesh_row(m, index, len(names), radii=False) for m in meshes])
    kin = kin.reshape(len(meshes), len(names))
    force = (
        np.array([mesh_row(m, index, len(names), radii=True) for m in meshes]).reshape(kin.shape)
        if has_radii
        else kin
    )
    exact = all(m.teeth_a is not None and m.teeth_b is not None for m in meshes)
    shafts = edges_of(g, "shaft")
    links = edges_of(g, "link")
    elements = {
        e.id: _Element(e.id, kind, e.a, e.b)
        for kind in ("clutch", "brake")
        for e in edges_of(g, kind)
    }

    base = merge(g, (), rigid_shafts=True)
    n0 = len(base.coordinates)
    group_of = {name: base.index.get(name, -1) for name in names}
    group_of[GROUND] = -1
    if exact:
        expr, d0 = _exact_base(meshes, group_of, n0)
        B = np.array([[float(expr[c].get(f, 0)) for f in range(d0)] for c in range(n0)])
        basis = _orthonormal(B.reshape(n0, d0))
    else:
        basis = null_space(kin @ base.T, n0)
        d0 = basis.shape[1]
    basis = np.vstack([basis, np.zeros((1, d0))])

    def row(body: str) -> np.ndarray:
        return basis[group_of[body]]

    def exact_row(body: str) -> list[Fraction]:
        c = group_of[body]
        return [Fraction(0)] * d0 if c < 0 else [Fraction(expr[c].get(f, 0)) for f in range(d0)]

    element_rows = {e.id: row(e.a) - row(e.b) for e in elements.values()}
    exact_rows = exact_io = None
    if exact:
        exact_rows = {
            e.id: _integers([x - y for x, y in zip(exact_row(e.a), exact_row(e.b))])[0]
            for e in elements.values()
        }
        exact_io = (
            _integers(exact_row(g.graph["input"])),
            _integers(exact_row(g.graph["output"])),
        )

    # equilibrium: A_b over the full coordinates; its null space is the base motion space
    A_b = np.vstack([force, incidence_matrix(shafts, names), incidence_matrix(links, names)])
    motion = _orthonormal(basis[[group_of[n] for n in names]])
    bodies = {g.graph["input"], g.graph["output"]}
    bodies |= {x for e in elements.values() for x in (e.a, e.b)}
    bodies.discard(GROUND)
    unit = _unit_solutions(A_b, motion, [index[b] for b in sorted(bodies)])
    return RigidModel(
        graph=g,
        full=tuple(names),
        input=g.graph["input"],
        output=g.graph["output"],
        meshes=meshes,
        kin_rows=kin,
        force_rows=force,
        has_radii=has_radii,
        exact=exact,
        shaft_rows=A_b[len(meshes) : len(meshes) + len(shafts)],
        shaft_ids=tuple(s.id for s in shafts),
        element_ids=tuple(elements),
        elements=elements,
        group_of=group_of,
        base_dof=d0,
        basis=basis,
        element_rows=element_rows,
        exact_rows=exact_rows,
        exact_io=exact_io,
        motion=motion,
        unit_solutions=dict(zip(sorted(bodies), unit.T)),
        base_row_sums=A_b.sum(axis=1),
        base_redundancy=int(A_b.shape[0] - (len(names) - d0)),
    )


def _exact_base(
    meshes: tuple[MeshEdge, ...], group_of: dict[str, int], n0: int
) -> tuple[list[dict[int, Fraction]], int]:
    """Every base coordinate as a combination of d0 free ones, exactly: (rows, d0).

    The tooth-count rows are sparse (three entries), and so are the rows of the reduced echelon
    form of a transmission (at most d0 + 1 entries each), so a sparse elimination that picks
    short rows and rare columns first (Markowitz) costs little where the dense one, 400 × 400
    in fractions for 200 sets, takes minutes.
    """
    active: dict[int, dict[int, Fraction]] = {}
    for k, m in enumerate(meshes):
        r: dict[int, Fraction] = {}
        terms = [(m.gear_a, m.teeth_a), (m.gear_b, m.sign * m.teeth_b)]
        if m.carrier is not None:
            terms.append((m.carrier, -(m.teeth_a + m.sign * m.teeth_b)))
        for body, coef in terms:
            c = group_of[body]
            if c >= 0:
                r[c] = r.get(c, 0) + Fraction(coef)
        r = {c: v for c, v in r.items() if v != 0}
        if r:
            active[k] = r
    rows_of: dict[int, set[int]] = {}
    for k, r in active.items():
        for c in r:
            rows_of.setdefault(c, set()).add(k)
    pivots: list[tuple[int, dict[int, Fraction]]] = []
    while active:
        k = min(active, key=lambda k: (len(active[k]), k))
        r = active.pop(k)
        for c in r:
            rows_of[c].discard(k)
        p = min(r, key=lambda c: (len(rows_of[c]), c))
        inv = 1 / r[p]
        r = {c: v * inv for c, v in r.items()}
        for other in sorted(rows_of[p]):
            o = active[other]
            f = o[p]
            for c, v in r.items():
                nv = o.get(c, 0) - f * v
                if nv != 0:
                    if c not in o:
                        rows_of[c].add(other)
                    o[c] = nv
                elif c in o:
                    del o[c]
                    rows_of[c].discard(other)
            if not o:
                del active[other]
        pivots.append((p, r))
    pivot_cols = {p for p, _ in pivots}
    free = [c for c in range(n0) if c not in pivot_cols]
    expr: list[dict[int, Fraction]] = [{} for _ in range(n0)]
    for f, c in enumerate(free):
        expr[c] = {f: Fraction(1)}
    # a pivot row holds its pivot, free columns and columns pivoted after it
    for p, r in reversed(pivots):
        e: dict[int, Fraction] = {}
        for c, v in r.items():
            if c != p:
                for f, w in expr[c].items():
                    e[f] = e.get(f, 0) - v * w
        expr[p] = {f: w for f, w in e.items() if w != 0}
    return expr, len(free)


def _orthonormal(B: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the columns of B (independent columns), by QR."""
    if B.shape[1] == 0:
        return np.zeros(B.shape)
    scale = np.abs(B).max(axis=0)
    q, _ = np.linalg.qr(B / np.where(scale > 0, scale, 1.0))
    return q


def _unit_solutions(A_b: np.ndarray, P: np.ndarray, cols: list[int]) -> np.ndarray:
    """pinv(A_bᵀ)·e_j for the columns j: the base constraint forces that balance a unit torque
    on body j less its part along the base motions P (which no base constraint can take).

    Without redundant base rows [A_bᵀ | P] is square and regular, and one sparse LU gives them;
    with redundant rows, a dense least-squares solve gives the minimum-norm ones.
    """
    nf, m_b = A_b.shape[1], A_b.shape[0]
    rhs = np.zeros((nf, len(cols)))
    rhs[cols, range(len(cols))] = 1.0
    if not cols:
        return np.zeros((m_b, 0))
    if m_b + P.shape[1] == nf:
        S = scipy.sparse.hstack(
            [scipy.sparse.csc_matrix(A_b.T), scipy.sparse.csc_matrix(P)], format="csc"
        )
        try:
            return scipy.sparse.linalg.splu(S).solve(rhs)[:m_b]
        except RuntimeError:  # singular in floats after all: the dense way below
            pass
    return np.linalg.lstsq(A_b.T, rhs, rcond=None)[0]


def _proportional(row: np.ndarray, ref: np.ndarray) -> float | None:
    """μ with row = μ·ref, or None when row is not a multiple of ref."""
    mu = float(row @ ref) / float(ref @ ref)
    return mu if np.linalg.norm(row - mu * ref) <= _TOL else None


def _held(rm: RigidModel, engaged: tuple[str, ...]) -> set[int]:
    """Base coordinates an engaged state holds (-1 stands for the base's held ones and ground)."""
    parent: dict[int, int] = {-1: -1}

    def find(x: int) -> int:
        parent.setdefault(x, x)
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for eid in engaged:
        e = rm.elements[eid]
        ra, rb = find(rm.group_of[e.a]), find(rm.group_of[e.b])
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)  # -1 leads: ground's group
    return {x for x in parent if find(x) == -1}


def _integers(row: list[Fraction]) -> tuple[list[int], Fraction]:
    """(integers, α) with integers = α·row, the smallest such."""
    den = math.lcm(*(x.denominator for x in row)) if row else 1
    ints = [int(x * den) for x in row]
    g = math.gcd(*ints) if ints else 0
    if g > 1:
        ints = [x // g for x in ints]
        return ints, Fraction(den, g)
    return ints, Fraction(den)


def _reduce(r: list[int], echelon: list[tuple[int, list[int]]]) -> tuple[list[int], int, int]:
    """(r', p, q): r' = (p/q)·r less a combination of the echelon rows, zero at their pivots.

    Fraction-free: integer row operations, each result divided by its gcd (the factor goes
    into p/q), so the numbers stay as short as the data allows.
    """
    num = den = 1
    for pc, p in echelon:
        b = r[pc]
        if b:
            a = p[pc]
            r = [a * x - b * y for x, y in zip(r, p)]
            num *= a
            g = math.gcd(*r)
            if g == 0:
                break
            if g > 1:
                r = [x // g for x in r]
                den *= g
    return r, num, den


def _exact_class(rm: RigidModel, engaged: tuple[str, ...]) -> tuple[Kind, int, Fraction | None]:
    """(kind, dof, ratio) exactly: the definitions of docs/kinematics.md in integers.

    The input and output speeds, as functionals on the base motions, are reduced modulo the
    engaged rows E. The input cannot turn if its reduced row is zero; the output likewise; it
    follows the input, ω_out = μ·ω_in, if its reduced row is μ times the input's.
    """
    assert rm.exact_rows is not None and rm.exact_io is not None
    echelon: list[tuple[int, list[int]]] = []
    for e in engaged:
        r, _, _ = _reduce(rm.exact_rows[e], echelon)
        pc = next((c for c, x in enumerate(r) if x), None)
        if pc is not None:
            echelon.append((pc, r))
    dof = rm.base_dof - len(echelon)
    (in_row, a_in), (out_row, a_out) = rm.exact_io
    w_in, p_in, q_in = _reduce(in_row, echelon)
    j = next((c for c, x in enumerate(w_in) if x), None)
    if j is None:
        return "tie-up", dof, None
    w_out, p_out, q_out = _reduce(out_row, echelon)
    if not any(w_out):
        return "output-held", dof, None
    if w_out[j] == 0 or any(w_out[j] * x != w_in[j] * y for x, y in zip(w_in, w_out)):
        return "neutral", dof, None
    # on the state's motions ω_in = w_in·q_in/(p_in·α_in) and ω_out = w_out·q_out/(p_out·α_out)
    ratio = Fraction(w_in[j] * q_in * p_out, w_out[j] * q_out * p_in) * a_out / a_in
    return "drive", dof, ratio


def analyse_state(rm: RigidModel, engaged: Iterable[str] = ()) -> StateResult:
    """Classify one clutch state and, for a drive, give its ratio, speeds and torques.

    With tooth counts everywhere the class, dof and ratio are exact; otherwise they follow
    from floating null spaces with the tolerance ``_TOL`` on rows of orthonormal bases.
    """
    engaged = _check_engaged(rm.graph, engaged, rm.element_ids)
    d0 = rm.base_dof
    if rm.exact:
        kind, dof, exact = _exact_class(rm, engaged)
        if kind != "drive":
            return StateResult(engaged, kind, dof)
    E = np.array([rm.element_rows[e] for e in engaged]).reshape(len(engaged), d0)
    _, sv, Vt = np.linalg.svd(E)  # Vt is d0 × d0 even for no rows
    held = _held(rm, engaged)
    g_in, g_out = rm.group_of[rm.input], rm.group_of[rm.output]
    if rm.exact:
        K = Vt[d0 - dof :].T
        n_in = rm.basis[g_in] @ K
        ratio = float(exact)
    else:
        # E's rows are differences of rows of an orthonormal basis: of order one, so the
        # rank tolerance is absolute (a relative one would count rounding noise as rank)
        dof = d0 - int((sv > _TOL).sum())
        K = Vt[d0 - dof :].T
        n_in = rm.basis[g_in] @ K
        if g_in in held or dof == 0 or np.linalg.norm(n_in) <= _TOL:
            return StateResult(engaged, "tie-up", dof)
        n_out = rm.basis[g_out] @ K
        if g_out in held or np.linalg.norm(n_out) <= _TOL:
            return StateResult(engaged, "output-held", dof)
        mu_out = _proportional(n_out, n_in)
        if mu_out is None or abs(mu_out) <= _TOL:
            return StateResult(engaged, "neutral", dof)
        ratio, exact = 1.0 / mu_out, None

    # a drive: speeds of everything the input determines
    groups = np.array([rm.group_of[name] for name in rm.full])
    rows = rm.basis[groups] @ K
    mus = rows @ n_in / float(n_in @ n_in)
    off = np.linalg.norm(rows - np.outer(mus, n_in), axis=1)
    speeds: dict[str, float | None] = {}
    idle = []
    for name, grp, mu, res in zip(rm.full, groups.tolist(), mus.tolist(), off.tolist()):
        if grp in held:
            speeds[name] = 0.0
        elif res <= _TOL:
            speeds[name] = mu
        else:
            speeds[name] = None
            idle.append(name)

    on = set(engaged)
    slips: dict[str, float | None] = {}
    for e in rm.elements.values():
        if e.id in on:
            continue
        if e.kind == "clutch":
            wa, wb = speeds[e.a], speeds[e.b]
            slips[e.id] = None if wa is None or wb is None else wa - wb
        else:
            slips[e.id] = speeds[e.a]

    torque = _equilibrium(rm, engaged)
    return StateResult(
        engaged,
        "drive",
        dof,
        ratio=ratio,
        ratio_exact=exact,
        idle=tuple(idle),
        speeds=speeds,
        slips=slips,
        **torque,
    )


def _equilibrium(rm: RigidModel, engaged: tuple[str, ...]) -> dict:
    """Constraint forces for a unit input torque: [A_bᵀ | Jᵀ | e_out]·[λ_b; λ_J; τ] = −e_in.

    A_b are the base rows (mesh forces, shafts, links), J the engaged elements' rows. With P an
    orthonormal basis of the base motions (A_b·P = 0), the part along P involves only the few
    unknowns y = [λ_J; τ]: Pᵀ·[Jᵀ | e_out]·y = −Pᵀ·e_in (d0 equations). The rest gives
    λ_b = pinv(A_bᵀ)·r(y), r = −e_in − Jᵀλ_J − e_out·τ, a combination of the unit solutions
    kept in the model. Where y is not unique (statically indeterminate), the y that minimises
    ‖λ_b‖² + ‖y‖² is taken: the minimum-norm solution of the whole system.
    """
    on = set(engaged)
    elements = [rm.elements[e] for e in rm.element_ids if e in on]
    P = rm.motion
    d0 = P.shape[1]
    gi = {name: k for k, name in enumerate(rm.full)}

    def p_row(body: str) -> np.ndarray:
        return np.zeros(d0) if body == GROUND else P[gi[body]]

    def u_col(body: str) -> np.ndarray:
        return np.zeros(len(rm.base_row_sums)) if body == GROUND else rm.unit_solutions[body]

    M = np.column_stack([*(p_row(e.a) - p_row(e.b) for e in elements), p_row(rm.output)])
    C = -np.column_stack([*(u_col(e.a) - u_col(e.b) for e in elements), u_col(rm.output)])
    c0 = -u_col(rm.input)
    rhs = -p_row(rm.input)
    U, s, Vt = np.linalg.svd(M)
    r = int((s > 1e-10 * max(s[0], 1e-300)).sum()) if s.size else 0
    y = Vt[:r].T @ ((U[:, :r].T @ rhs) / s[:r])
    Z = Vt[r:].T
    if Z.shape[1]:
        w, *_ = np.linalg.lstsq(np.vstack([C @ Z, Z]), -np.concatenate([c0 + C @ y, y]), rcond=None)
        y = y + Z @ w
    lam_b = c0 + C @ y
    lam_j, tau_load = y[:-1], y[-1]
    redundancy = rm.base_redundancy + M.shape[1] - r
    nm, ns = len(rm.meshes), len(rm.shaft_ids)
    mesh_l, shaft_l = lam_b[:nm], lam_b[nm : nm + ns]
    # torque each constraint puts on ground: minus the sum of its row (rows sum to zero
    # when nothing of them is grounded)
    j_sums = np.array([(e.a != GROUND) - (e.b != GROUND) for e in elements], dtype=float)
    housing = -float(rm.base_row_sums @ lam_b + j_sums @ lam_j)
    return {
        "output_torque": float(-tau_load),
        "reactions": {e.id: float(v) for e, v in zip(elements, lam_j)},
        "housing_torque": housing,
        # λ of a spring row is minus what the spring carries: report the elastic model's
        # sign (mesh force n·k·δ, compression positive; shaft torque k·(θ_a − θ_b))
        "shaft_torques": {sid: -float(v) for sid, v in zip(rm.shaft_ids, shaft_l)},
        "mesh_forces": {
            m.id: (-float(v) if rm.has_radii else None) for m, v in zip(rm.meshes, mesh_l)
        },
        "indeterminate": redundancy > 0,
        "redundancy": int(redundancy),
    }


def analyse_all(g: nx.MultiGraph, only: Iterable[Iterable[str]] | None = None) -> list[StateResult]:
    """Every clutch state (or the given ones), analysed."""
    rm = rigid_model(g)
    return [analyse_state(rm, s) for s in states(g, only)]


# The most shift elements a full enumeration is meant for: 2^18 states took 10 s (the 8HP70
# with 13 extra elements) to 18-34 s (a 200-set chain) and 0.35 GB; each element more doubles
# it. Measured with benchmarks/bench_large.py --elements, see docs/kinematics.md, "Cost".
MAX_ENUMERATED_ELEMENTS = 18


def state_count(source: nx.MultiGraph | Transmission) -> int:
    """How many clutch states a full enumeration would analyse: 2^(clutches + brakes).

    Cheap (no analysis), so a caller can decide before enumerating; above
    2^MAX_ENUMERATED_ELEMENTS states, ask for ``--state`` instead.
    """
    if isinstance(source, Transmission):
        return 2 ** (len(source.clutches) + len(source.brakes))
    return 2 ** len(element_ids(source))


# ------------------------------------------------------------------------- gear table


@dataclass(frozen=True)
class Gear:
    """One ratio of the transmission and the clutch states that give it."""

    name: str  # "1", "2", ... forward; "R1", "R2", ... reverse
    ratio: float
    ratio_exact: Fraction | None
    states: tuple[tuple[str, ...], ...]
    step: float | None  # ratio of the previous gear over this one


@dataclass(frozen=True)
class Shift:
    """Two gears one element apart: release one, apply another (a clutch-to-clutch shift)."""

    from_gear: str
    to_gear: str
    release: str
    apply: str
    from_state: tuple[str, ...]
    to_state: tuple[str, ...]


@dataclass(frozen=True)
class GearTable:
    forward: tuple[Gear, ...]
    reverse: tuple[Gear, ...]
    spread: float | None
    shifts: tuple[Shift, ...]


def gear_table(results: list[StateResult], rtol: float = 1e-9) -> GearTable:
    """Statically determinate drive states grouped by ratio: gear 1 the largest forward."""
    drives = [r for r in results if r.is_drive and not r.indeterminate]

    def group(rs: list[StateResult], prefix: str) -> list[Gear]:
        rs = sorted(rs, key=lambda r: -abs(r.ratio))
        gears: list[list[StateResult]] = []
        for r in rs:
            if gears and abs(r.ratio - gears[-1][0].ratio) <= rtol * abs(r.ratio):
                gears[-1].append(r)
            else:
                gears.append([r])
        out = []
        for k, grp in enumerate(gears):
            ratio = grp[0].ratio
            step = None if k == 0 else gears[k - 1][0].ratio / ratio
            out.append(
                Gear(
                    f"{prefix}{k + 1}",
                    ratio,
                    grp[0].ratio_exact,
                    tuple(r.engaged for r in grp),
                    step,
                )
            )
        return out

    forward = group([r for r in drives if r.ratio > 0], "")
    reverse = group([r for r in drives if r.ratio < 0], "R")
    spread = forward[0].ratio / forward[-1].ratio if forward else None
    name_of = {s: gear.name for gear in (*forward, *reverse) for s in gear.states}
    shifts = []
    sts = list(name_of)
    for a_idx, a in enumerate(sts):
        for b in sts[a_idx + 1 :]:
            sa, sb = set(a), set(b)
            if len(sa) == len(sb) and len(sa - sb) == 1 and name_of[a] != name_of[b]:
                (rel,), (app,) = sa - sb, sb - sa
                first, second = (
                    (a, b) if _gear_order(name_of[a]) < _gear_order(name_of[b]) else (b, a)
                )
                rel, app = (rel, app) if first == a else (app, rel)
                shifts.append(Shift(name_of[first], name_of[second], rel, app, first, second))
    shifts.sort(key=lambda s: (_gear_order(s.from_gear), _gear_order(s.to_gear), s.from_state))
    return GearTable(tuple(forward), tuple(reverse), spread, tuple(shifts))


def _gear_order(name: str) -> tuple[int, int]:
    return (1, int(name[1:])) if name.startswith("R") else (0, int(name))


__all__ = [
    "MAX_ENUMERATED_ELEMENTS",
    "Gear",
    "GearTable",
    "RigidModel",
    "Shift",
    "StateResult",
    "analyse_all",
    "analyse_state",
    "gear_table",
    "rigid_model",
    "state_count",
]

"""Time simulation of a transmission through clutch shifts, with backlash and friction.

Between events the motion is linear: the clutch state fixes the topology (T), the backlash
contact pattern fixes which meshes push, and the slipping friction elements apply known
torques. Each such stretch is integrated exactly for forcing that is linear over a step
(``_kernel.run``, matrices cached per topology and pattern). Events end a stretch:

- scheduled engage/release, met exactly (the step before them is shortened);
- a mesh entering or leaving its backlash band, a slip that reverses, a locked friction
  element or a stuck body whose torque exceeds its capacity: found after a step and located
  by bisection to step/2^event_resolution.

At an event the state is mapped to the new coordinates without losing motion: every body
keeps its angle (merged bodies keep their angle differences as offsets θ0, so
θ_full = T·q + θ0) and, when bodies merge, the merged group takes the common speed that
conserves their angular momentum; the kinetic energy lost is booked as impact loss.
"""

from __future__ import annotations

import sys as _sys
import time as _time
from dataclasses import dataclass, field

import numpy as np

from ..analysis.kinematics import analyse_state, rigid_model
from ..config.scenario import (
    ConstantLoad,
    RampTorque,
    Scenario,
    StepTorque,
    VehicleLoad,
    ViscousLoad,
)
from ..config.schema import GROUND, Transmission
from ..errors import ModelError, SolverError
from ..structure.assembly import assemble
from ..structure.graph import build_graph, coordinates_of, edges_of
from ..structure.topology import merge
from . import kernel as _kernel

_MAX_CHUNK = 4000  # steps per compiled call: bounds memory and paces the progress bar
_HINT = (
    "the model is unstable or its numbers too large for double precision: check the "
    "torques, speeds, stiffnesses and inertias and their units (N·m, rad/s, N/m, kg·m²)"
)


# --------------------------------------------------------------------------- model


@dataclass
class Joint:
    """A friction element: a clutch with the friction model, or a body's Coulomb friction."""

    key: str  # element id, or "friction:<body>"
    a: str
    b: str  # a body or ground
    element: str | None  # the clutch/brake id, None for body friction
    peak: float  # capacity at full apply [N·m]
    fill: float = 0.0
    release: float = 0.0
    t_on: float | None = None  # None: not applied
    t_off: float | None = None
    cap_at_off: float = 0.0

    def capacity(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if self.element is None:
            return np.full_like(t, self.peak)
        if self.t_on is None:
            return np.zeros_like(t)
        on = np.clip((t - self.t_on) / self.fill, 0.0, 1.0) if self.fill > 0 else np.ones_like(t)
        cap = self.peak * np.where(t >= self.t_on, on, 0.0)
        if self.t_off is not None:
            off = (
                np.clip(1.0 - (t - self.t_off) / self.release, 0.0, 1.0)
                if self.release > 0
                else np.zeros_like(t)
            )
            cap = np.where(t >= self.t_off, self.cap_at_off * off, cap)
        return cap

    @property
    def active(self) -> bool:
        return self.element is None or self.t_on is not None


@dataclass
class Model:
    """Everything the simulation needs from the transmission and the scenario."""

    scenario: Scenario
    transmission: Transmission
    graph: object
    names: list[str]
    m: np.ndarray  # full inertias (loads included)
    K_lin: np.ndarray
    C_lin: np.ndarray
    Rb: np.ndarray  # backlash mesh rows (full)
    kb: np.ndarray  # n·k per backlash mesh
    cb: np.ndarray
    band: np.ndarray  # b per backlash mesh
    backlash_ids: list[str]
    sources: list  # torque specs
    const_load: np.ndarray  # full constant load torques
    ideal: set[str]
    joints: dict[str, Joint]
    drag: np.ndarray  # aerodynamic drag coefficient of every body [N·m·s²/rad²], 0: none
    index: dict[str, int]

    @property
    def drag_body(self) -> str | None:
        """The first body with aerodynamic drag, None if there is none."""
        on = np.flatnonzero(self.drag > 0)
        return self.names[on[0]] if on.size else None

    def source_torque(self, t: np.ndarray) -> np.ndarray:
        """External torques on every body at times t: (len(t), n_full)."""
        out = np.zeros((len(t), len(self.names)))
        for spec in self.sources:
            out[:, self.index[spec.body]] += spec.at(t)
        out += self.const_load
        return out


def build_model(sc: Scenario, t: Transmission) -> Model:
    g = build_graph(t)
    full = assemble(g)
    names = coordinates_of(g)
    index = {n: i for i, n in enumerate(names)}
    meshes = edges_of(g, "mesh")
    default_b = sc.backlash.get("default")
    band = np.array(
        [sc.backlash.get(m.id, default_b if default_b is not None else m.backlash) for m in meshes]
    )
    lin = band <= 0
    R = full.R
    K_lin = (R[lin].T * full.mesh_stiffness[lin]) @ R[lin]
    C_lin = (R[lin].T * full.mesh_damping[lin]) @ R[lin]
    D = full.D
    K_lin += (D.T * full.shaft_stiffness) @ D
    C_lin += (D.T * full.shaft_damping) @ D
    m = full.inertia.copy()
    const_load = np.zeros(len(names))
    coulomb = {}
    drag = np.zeros(len(names))
    for f in sc.friction:
        i = index[f.body]
        C_lin[i, i] += f.viscous
        coulomb[f.body] = coulomb.get(f.body, 0.0) + f.static
    for load in sc.loads:
        i = index[load.body]
        if isinstance(load, ConstantLoad):
            const_load[i] -= load.torque
        elif isinstance(load, ViscousLoad):
            C_lin[i, i] += load.coefficient
        elif isinstance(load, VehicleLoad):
            m[i] += load.inertia
            if load.rolling > 0:
                coulomb[load.body] = coulomb.get(load.body, 0.0) + load.rolling
            drag[i] += load.aero
    joints: dict[str, Joint] = {}
    for body, static in coulomb.items():
        if static > 0:
            joints[f"friction:{body}"] = Joint(f"friction:{body}", body, GROUND, None, static)
    elements = {e.id: e for kind in ("clutch", "brake") for e in edges_of(g, kind)}
    ideal = set()
    for eid, e in elements.items():
        spec = sc.elements.get(eid)
        if spec is not None and spec.model == "friction":
            joints[eid] = Joint(
                eid, e.a, e.b, eid, spec.mu * spec.capacity, spec.fill_time, spec.release_time
            )
        else:
            ideal.add(eid)
    return Model(
        scenario=sc, transmission=t, graph=g, names=names, m=m, K_lin=K_lin, C_lin=C_lin,
        Rb=R[~lin], kb=full.mesh_stiffness[~lin], cb=full.mesh_damping[~lin], band=band[~lin],
        backlash_ids=[mm.id for mm, keep in zip(meshes, ~lin) if keep], sources=list(sc.torques),
        const_load=const_load, ideal=ideal, joints=joints, drag=drag, index=index,
    )  # fmt: skip


# --------------------------------------------------------------------------- systems


class Mode:
    """What the backlash patterns of one topology share: the merge (T), the reduced
    inertias and linear matrices, the backlash rows, and the lock weights."""

    def __init__(self, model: Model, ideal: frozenset, locked: frozenset):
        g = model.graph
        extra = [(model.joints[k].a, model.joints[k].b) for k in locked]
        self.topo = merge(g, sorted(ideal), extra=extra)
        self.T = T = self.topo.T
        self.n = T.shape[1]
        self.m_r = T.T @ model.m
        if np.any(self.m_r <= 0):
            raise SolverError("a coordinate without inertia")
        self.K_lin = T.T @ model.K_lin @ T  # without the backlash meshes: for the kernel's
        self.C_lin = T.T @ model.C_lin @ T  # own right-hand side at contact changes
        self.rb = model.Rb @ T
        # the fastest rate any contact pattern can have (every mesh in contact): it sizes
        # the pieces of an event step. The damping counts: a damped mesh on a light body
        # decays at c·r²/J, faster than its stiffness rings (2e6 against 1e5 1/s)
        k_all = self.K_lin + (self.rb.T * model.kb) @ self.rb
        c_all = self.C_lin + (self.rb.T * model.cb) @ self.rb
        scale = 1.0 / np.sqrt(self.m_r)
        top = np.linalg.eigvalsh(scale[:, None] * k_all * scale[None, :])[-1]
        n = self.n
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -k_all / self.m_r[:, None]
        A[n:, n:] = -c_all / self.m_r[:, None]
        damped = np.max(np.abs(np.linalg.eigvals(A))) if n else 0.0
        self.rate = float(max(np.sqrt(max(top, 1.0)), damped))
        self.locked = sorted(locked)
        # λ_e = W[:, e]ᵀ·F_full: the torque each locked joint carries, accelerations eliminated
        self.W = _lock_weights(model, T, self.m_r, ideal, self.locked)
        # aerodynamic drag per coordinate: the merged bodies turn as one, their coefficients
        # add; l_drag weighs each coordinate's drag torque into the locked joints' torques
        # (λ = Wᵀ·F_full with F_b = −c_b·ω|ω| on each body b of the coordinate)
        cc = T.T @ model.drag
        self.drag_idx = np.flatnonzero(cc > 0).astype(np.int64)
        self.drag_cc = cc[self.drag_idx]
        share = model.drag[:, None] * T[:, self.drag_idx] / np.maximum(self.drag_cc, 1e-300)
        self.l_drag = np.ascontiguousarray(self.W.T @ share)


def _lock_weights(model: Model, T: np.ndarray, m_r: np.ndarray, ideal, locked: list[str]):
    """W with λ_e = W[:, e]ᵀ F_full for forces F_full (θ̈ eliminated): the torque joint e
    applies to the bodies on its ``a`` side."""
    names = model.names
    W = np.zeros((len(names), len(locked)))
    if not locked:
        return W
    g = model.graph
    joins = [(lk.a, lk.b, None) for lk in edges_of(g, "link")]
    joins += [
        (e.a, e.b, None) for k in ("clutch", "brake") for e in edges_of(g, k) if e.id in ideal
    ]
    joins += [(model.joints[k].a, model.joints[k].b, k) for k in locked]
    MT = model.m[:, None] * T
    P = T @ (MT.T / m_r[:, None])  # T·M_r⁻¹·Tᵀ·M
    for col, key in enumerate(locked):
        side = _side(joins, key, model.joints[key].a, model.joints[key].b)
        if side is None:
            continue  # redundant: its torque is not determined; it never breaks away
        s = np.zeros(len(names))
        for body in side:
            s[model.index[body]] = 1.0
        W[:, col] = P @ s - s
    return W


class System:
    """The linear system of one topology and backlash pattern, with its step matrices."""

    def __init__(self, model: Model, mode: Mode, pattern: tuple, h: float):
        self.model = model
        self.mode = mode
        self.topo, self.T, self.n, self.m_r = mode.topo, mode.T, mode.n, mode.m_r
        self.K_lin, self.C_lin, self.rb = mode.K_lin, mode.C_lin, mode.rb
        self.locked, self.W = mode.locked, mode.W
        pat = np.array(pattern, dtype=float)
        contact = pat != 0
        Rc = model.Rb[contact]
        self.K_full = model.K_lin + (Rc.T * model.kb[contact]) @ Rc
        self.C_full = model.C_lin + (Rc.T * model.cb[contact]) @ Rc
        self.g_full = Rc.T @ (model.kb[contact] * pat[contact] * model.band[contact])
        rc = self.rb[contact]
        self.K = self.K_lin + (rc.T * model.kb[contact]) @ rc
        self.C = self.C_lin + (rc.T * model.cb[contact]) @ rc
        self.pattern = np.array(pattern, dtype=np.int64)
        self.kc = np.ascontiguousarray(np.hstack([self.K, self.C]))  # q̈ = M⁻¹(u − [K C]·x)
        self._levels = None
        self._energy = None
        self._lock = None
        self.h = h

    def levels(self, count: int) -> np.ndarray:
        """Step matrices [Φ | Γa | Γb] for h, h/2, …, h/2^count, stacked for the compiled
        loop (``_kernel.levels``: one exponential at the finest step, then doubling in
        balanced variables)."""
        self._build(count)
        return self._levels

    def energy(self, count: int) -> np.ndarray:
        """The energy rows of the same steps: the damping form and the mean angle over a
        step, exact for the linear system as the steps are (``_kernel.levels``)."""
        self._build(count)
        return self._energy

    def _build(self, count: int) -> None:
        if self._levels is None or self._levels.shape[0] != count + 1:
            self._levels, self._energy = _kernel.levels(
                self.K, self.C, 1.0 / self.m_r, self.h / 2**count, count
            )

    def lock_matrix(self) -> np.ndarray:
        """λ = L·x + Wᵀ(τ + f0) for the locked joints."""
        if self._lock is None:
            W = self.W
            self._lock = np.hstack([-W.T @ self.K_full @ self.T, -W.T @ self.C_full @ self.T])
        return self._lock


def _side(joins, key, a, b):
    """Bodies reached from ``a`` through the joins other than ``key``; None if ``b`` is too."""
    adj: dict[str, list[str]] = {}
    for u, v, k in joins:
        if k == key:
            continue
        adj.setdefault(u, []).append(v)
        adj.setdefault(v, []).append(u)
    seen, todo = {a}, [a]
    while todo:
        u = todo.pop()
        for v in adj.get(u, ()):
            if v not in seen:
                seen.add(v)
                todo.append(v)
    if b in seen:
        return None
    seen.discard(GROUND)
    return seen


class Bank:
    """The systems of one topology, one per backlash contact pattern met so far, stacked for
    the compiled loop so it can switch pattern without coming back to Python. The stacks
    grow by doubling, so adding a system mostly copies only its own matrices."""

    def __init__(self, levels: int):
        self.levels = levels
        self.systems: list[System] = []
        self.codes: dict[int, int] = {}
        self._stack: list[np.ndarray] = []

    def add(self, sys: System) -> int:
        c = int(_kernel._code(sys.pattern))  # the key the compiled loop looks patterns up by
        if c in self.codes:
            return self.codes[c]
        k = len(self.systems)
        self.codes[c] = k
        self.systems.append(sys)
        parts = (
            np.array(c), sys.levels(self.levels), sys.lock_matrix(), sys.g_full, sys.K_full,
            sys.energy(self.levels), sys.kc,
        )  # fmt: skip
        if not self._stack:  # room for 64 patterns; untouched memory costs no pages
            self._stack = [np.empty((64, *np.shape(a)), dtype=np.asarray(a).dtype) for a in parts]
        elif k == len(self._stack[0]):
            self._stack = [np.concatenate([a, np.empty_like(a)]) for a in self._stack]
        for stack, a in zip(self._stack, parts):
            stack[k] = a
        return k

    def arrays(self, theta0: np.ndarray):
        k = len(self.systems)
        codes, steps, lms, gs, ks, forms, kcs = (a[:k] for a in self._stack)
        f0 = gs - ks @ theta0  # (S, n_full): constant spring forcing per pattern
        sys0 = self.systems[0]
        uconst = f0 @ sys0.T
        lconst = f0 @ sys0.W
        return codes, steps, uconst, lms, lconst, forms, kcs


# --------------------------------------------------------------------------- results


@dataclass
class Phase:
    start: float
    end: float
    engaged: str
    ratio: float | None
    peak_input_rpm: float
    peak_output_rpm: float
    shift_time: float | None
    clutch_energy: float
    peak_output_jerk: float


@dataclass
class SimulationResult:
    """Sampled results; angles [rad] and speeds [rad/s] of every body."""

    t: np.ndarray
    bodies: list[str]
    theta: np.ndarray
    omega: np.ndarray
    engaged: list[str]
    events: list[tuple[float, str, str]]
    phases: list[Phase]
    energy: dict[str, float]
    stats: dict[str, float] = field(default_factory=dict)
    input: str = ""
    output: str = ""

    def speed(self, body: str) -> np.ndarray:
        return self.omega[:, self.bodies.index(body)]

    def write_csv(self, path) -> None:
        cols = ["t"] + [f"theta_{b}" for b in self.bodies] + [f"omega_{b}" for b in self.bodies]
        data = np.column_stack([self.t, self.theta, self.omega])
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(",".join(cols) + ",engaged\n")
            for row, label in zip(data, self.engaged):
                fh.write(",".join(f"{v:.10g}" for v in row) + f",{label}\n")


# --------------------------------------------------------------------------- the run


class _Run:
    def __init__(self, model: Model, progress: bool):
        self.model = model
        sc = model.scenario
        self.h = sc.step
        self.levels = sc.event_resolution
        self.contact_levels = min(sc.contact_refinement, self.levels)
        self.systems: dict[tuple, System] = {}
        self.banks: dict[tuple, Bank] = {}
        self.modes: dict[tuple, Mode] = {}
        self.ideal: frozenset = frozenset(sc.initial_engaged) & frozenset(model.ideal)
        self.locked: frozenset = frozenset()
        self.slip: dict[str, int] = {}
        self.theta0 = np.zeros(len(model.names))
        self.events: list[tuple[float, str, str]] = []
        self.segments: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, str]] = []
        self.acc = np.zeros(5)
        self.counts = np.zeros(2, dtype=np.int64)  # steps tried, contact changes
        self.ddot = np.zeros(len(model.band))  # mesh deflection accelerations, last step
        self.marks: list[tuple[float, np.ndarray, float]] = []  # (t, acc, impacts) at stops
        self.impact = 0.0
        self.stored_initial: float | None = None  # before any impact at t = 0
        self.t_now = 0.0  # where the run is, and its state, for an overflow's message
        self.now: tuple[System, np.ndarray] | None = None
        self.steps_taken = 0
        self.progress = progress
        self.t0_wall = _time.perf_counter()
        self.last_print = 0.0
        for eid in sc.initial_engaged:
            if eid in model.joints:
                model.joints[eid].t_on = -1e9

    # -- systems and states
    def system(self, pattern) -> System:
        key = (self.ideal, self.locked, tuple(int(p) for p in pattern))
        if key not in self.systems:
            if key[:2] not in self.modes:
                self.modes[key[:2]] = Mode(self.model, self.ideal, self.locked)
            sys = System(self.model, self.modes[key[:2]], key[2], self.h)
            self.systems[key] = sys
            self.banks.setdefault(key[:2], Bank(self.levels)).add(sys)
        return self.systems[key]

    def expand(self, sys: System, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = sys.n
        return sys.T @ x[:n] + self.theta0, sys.T @ x[n:]

    def pattern_of(self, theta: np.ndarray) -> np.ndarray:
        out = np.empty(len(self.model.band), dtype=np.int64)
        _kernel.region(self.model.Rb @ theta, self.model.band, out)
        return out

    def enter(self, theta: np.ndarray, omega: np.ndarray) -> tuple[System, np.ndarray, float]:
        """Map the full state into the current mode's coordinates: each merged group takes
        the momentum-conserving common speed; returns the kinetic energy that costs."""
        if self.stored_initial is None:  # the state the run starts from, before any merge
            self.stored_initial = self.stored_energy(theta, omega)
        sys = self.system(self.pattern_of(theta))
        T, m = sys.T, self.model.m
        q = (T.T @ (m * theta)) / sys.m_r
        v = (T.T @ (m * omega)) / sys.m_r
        self.kinetic = 0.5 * np.sum(m * omega**2)
        loss = self.kinetic - 0.5 * np.sum(sys.m_r * v**2)
        self.theta0 = theta - T @ q
        return sys, np.concatenate([q, v]), max(loss, 0.0)

    def book(self, loss: float, t: float, why: str) -> None:
        """Book the kinetic energy a merge cost; log it as an event unless it is rounding
        (a lock at a slip speed that bisection left at 10⁻¹² of the speeds)."""
        self.impact += loss
        if loss > 1e-9 * max(self.kinetic, 1e-300):
            self.events.append((t, "impact", f"{why}: {loss:.4g} J"))

    def forcing(self, sys: System, times: np.ndarray):
        """Time-varying forcing over the samples: full torques on every body (sources and
        slipping friction), the sources alone, slip capacities, locked capacities."""
        model = self.model
        src = model.source_torque(times)
        tau = src.copy()
        slipping = [k for k in self.slip if self.slip[k] != 0]
        scap = np.zeros((len(times), len(slipping)))
        for j, key in enumerate(slipping):
            jt = model.joints[key]
            cap = jt.capacity(times)
            scap[:, j] = cap
            s = self.slip[key]
            tau[:, model.index[jt.a]] -= s * cap
            if jt.b != GROUND:
                tau[:, model.index[jt.b]] += s * cap
        lcap = np.zeros((len(times), len(sys.locked)))
        for j, key in enumerate(sys.locked):
            lcap[:, j] = model.joints[key].capacity(times)
        return tau, src, scap, lcap, slipping

    def constant_forcing(self, sys: System) -> np.ndarray:
        """g − K·θ0: the backlash offsets and the angle offsets of merged bodies, over bodies."""
        return sys.g_full - sys.K_full @ self.theta0

    def slip_rows(self, sys: System, slipping: list[str]) -> np.ndarray:
        model = self.model
        sr = np.zeros((len(slipping), sys.n))
        idx = sys.topo.index
        for j, key in enumerate(slipping):
            jt = model.joints[key]
            if jt.a in idx:
                sr[j, idx[jt.a]] += 1.0
            if jt.b in idx:
                sr[j, idx[jt.b]] -= 1.0
        return sr

    # -- decisions at events
    def lock_torques(self, sys: System, x: np.ndarray, t: float) -> np.ndarray:
        tau, *_ = self.forcing(sys, np.array([t]))
        lam = sys.lock_matrix() @ x + (tau[0] + self.constant_forcing(sys)) @ sys.W
        mode = sys.mode
        if mode.drag_idx.size:
            w = x[sys.n + mode.drag_idx]
            lam += mode.l_drag @ (-mode.drag_cc * w * np.abs(w))
        return lam

    def decide(self, sys: System, x: np.ndarray, t: float) -> tuple[System, np.ndarray]:
        """New friction states after an event; then enter the new mode."""
        model = self.model
        theta, omega = self.expand(sys, x)
        breaking = {}
        if sys.locked:
            caps = [model.joints[k].capacity(np.array([t]))[0] for k in sys.locked]
            for key, value, cap in zip(sys.locked, self.lock_torques(sys, x, t), caps):
                if abs(value) > cap:
                    breaking[key] = value
        candidates = []
        for key, s in self.slip.items():
            if s != 0:
                jt = model.joints[key]
                rel = omega[model.index[jt.a]] - (
                    0.0 if jt.b == GROUND else omega[model.index[jt.b]]
                )
                if s * rel <= 0:
                    candidates.append(key)
        if not breaking and not candidates:
            return self.system(self.pattern_of(theta)), x  # a backlash contact change only
        for key, value in breaking.items():
            self.slip[key] = -int(np.sign(value)) or 1
            self.events.append((t, "slip", f"{key} breaks away ({value:.4g} N·m)"))
        locked = set(self.locked) - set(breaking)
        return self._try_lock(theta, omega, t, locked, candidates, "event")

    def _try_lock(self, theta, omega, t, locked: set, candidates: list, why: str = "switch"):
        """Lock the candidates whose torque, once locked, is within their capacity; the rest
        slip on in the direction that torque drives them."""
        model = self.model
        candidates = list(candidates)
        while True:
            self.locked = frozenset(locked | set(candidates))
            for key in candidates:
                self.slip.pop(key, None)
            sys, x, loss = self.enter(theta, omega)
            if not candidates:
                break
            lam = dict(zip(sys.locked, self.lock_torques(sys, x, t)))
            cap = {k: model.joints[k].capacity(np.array([t]))[0] for k in candidates}
            rejected = [k for k in candidates if abs(lam[k]) > cap[k]]
            if not rejected:
                for key in candidates:
                    self.events.append((t, "lock", key))
                break
            for key in rejected:
                candidates.remove(key)
                self.slip[key] = -int(np.sign(lam[key])) or 1
        self.book(loss, t, why)
        return sys, x

    # -- schedule
    def apply(self, ev, theta, omega, t):
        model = self.model
        ideal = set(self.ideal)
        candidates = []
        for eid in ev.release:
            if eid in model.joints:
                jt = model.joints[eid]
                if jt.t_on is not None:
                    jt.cap_at_off = float(jt.capacity(np.array([t]))[0])
                    jt.t_off = t
                self.events.append((t, "release", eid))
            else:
                ideal.discard(eid)
                self.events.append((t, "release", eid))
        for eid in ev.engage:
            if eid in model.joints:
                jt = model.joints[eid]
                jt.t_on, jt.t_off = t, None
                rel = omega[model.index[jt.a]] - (
                    0.0 if jt.b == GROUND else omega[model.index[jt.b]]
                )
                if abs(rel) < 1e-12:
                    candidates.append(eid)
                else:
                    self.slip[eid] = int(np.sign(rel))
            else:
                ideal.add(eid)
            self.events.append((t, "engage", eid))
        self.ideal = frozenset(ideal)
        return self._try_lock(theta, omega, t, set(self.locked), candidates, "engage")

    def finish_releases(self, t: float) -> bool:
        """A friction element whose release ramp has ended stops acting."""
        changed = False
        for key, jt in self.model.joints.items():
            if (
                jt.element is not None
                and jt.t_off is not None
                and t >= jt.t_off + jt.release - 1e-12
            ):
                jt.t_on = jt.t_off = None
                self.slip.pop(key, None)
                if key in self.locked:
                    self.locked = self.locked - {key}
                changed = True
        return changed

    # -- main loop
    def units(self, t: float) -> int:
        """A time as a whole number of finest units h/2^L (where the run can stop)."""
        return int(round(t * (1 << self.levels) / self.h))

    def time(self, units: int) -> float:
        return units * self.h / (1 << self.levels)

    def run(self) -> SimulationResult:
        model, sc = self.model, self.model.scenario
        stride = int(round(1.0 / (sc.sample_rate * self.h)))
        theta = np.zeros(len(model.names))
        omega = self.initial_speeds()
        candidates = []
        for key, jt in model.joints.items():
            if not jt.active:
                continue
            rel = omega[model.index[jt.a]] - (0.0 if jt.b == GROUND else omega[model.index[jt.b]])
            if abs(rel) < 1e-12:
                candidates.append(key)
            else:
                self.slip[key] = int(np.sign(rel))
        sys, x = self._try_lock(theta, omega, 0.0, set(), candidates, "start")
        schedule = list(sc.schedule)
        for ev in [ev for ev in schedule if self.units(ev.time) == 0]:  # entries at t = 0
            schedule.remove(ev)
            sys, x = self.apply(ev, *self.expand(sys, x), 0.0)
        corners = [self.units(c) for c in _torque_corners(sc)]
        end = self.units(sc.duration)
        pos = 0
        seg_t, seg_x = [np.array([0.0])], [x[None].copy()]  # blocks of samples
        chunk = 32
        while pos < end:
            stops = [self.units(ev.time) for ev in schedule]
            stops += corners
            stops += [self.units(jt.t_off + jt.release) for jt in model.joints.values()
                      if jt.t_off is not None]  # fmt: skip
            stop = min([end, *[u for u in stops if u > pos]])
            sys, pos, event, rec_t, rec_x = self.advance(sys, x, pos, stop, chunk, stride)
            seg_t.append(rec_t)
            seg_x.append(rec_x)
            t = self.time(pos)
            self.t_now, self.now = t, (sys, x)
            if event:
                seg_t.append(np.array([t]))
                seg_x.append(x[None].copy())
                self.close(sys, seg_t, seg_x)
                sys, x = self.decide(sys, x, t)
                seg_t, seg_x = [np.array([t])], [x[None].copy()]
                chunk = 32
            elif pos == stop:
                seg_t.append(np.array([t]))
                seg_x.append(x[None].copy())
                self.close(sys, seg_t, seg_x)
                theta, omega = self.expand(sys, x)
                self.marks.append((t, self.acc.copy(), self.impact))
                for ev in [ev for ev in schedule if self.units(ev.time) == pos]:
                    schedule.remove(ev)
                    sys, x = self.apply(ev, theta, omega, t)
                    theta, omega = self.expand(sys, x)
                if self.finish_releases(t):
                    sys, x, loss = self.enter(theta, omega)
                    self.book(loss, t, "release")
                seg_t, seg_x = [np.array([t])], [x[None].copy()]
            else:
                chunk = min(2 * chunk, _MAX_CHUNK)
            self.tick(t, sc.duration)
        if self.progress and self.last_print:
            print(file=_sys.stderr)
        return self.result(sys, x)

    def advance(self, sys: System, x: np.ndarray, pos: int, stop: int, chunk: int, stride: int):
        """The compiled loop from position ``pos`` towards ``stop`` (finest units), at most
        ``chunk`` steps of h; x is updated in place.

        Returns (system reached, position reached, True if that is a slip/lock event, record
        times, record states)."""
        model = self.model
        unit = 1 << self.levels
        g0 = pos // unit  # the chunk's samples sit on the grid of h from step g0
        P_end = min(stop - g0 * unit, chunk * unit)
        nsteps = -(-P_end // unit)
        times = (g0 + np.arange(nsteps + 1)) * self.h
        if P_end == nsteps * unit and g0 * unit + P_end == stop:
            # the chunk ends on a stop (a torque corner, a schedule time): the left limit there
            times[-1] = np.nextafter(times[-1], -np.inf)
        tau, src, scap, lcap, slipping = self.forcing(sys, times)
        T, W = sys.T, sys.W
        U, lu, usrc = tau @ T, tau @ W, src @ T
        sr = self.slip_rows(sys, slipping)
        ssign = np.array([self.slip[k] for k in slipping], dtype=float)
        smask = np.array([model.joints[k].element is not None for k in slipping], dtype=float)
        mode = sys.mode
        rec_x = np.empty((nsteps // stride + 2, 2 * sys.n))
        rec_p = np.empty(nsteps // stride + 2)
        bank = self.banks[(self.ideal, self.locked)]
        s = bank.add(sys)
        pattern = sys.pattern.copy()
        P = pos - g0 * unit
        rec_t, rec_s = [], []
        banked = False  # a new contact pattern was just banked: check slip and lock at P
        rb0 = model.Rb @ self.theta0  # the offsets, fixed while the topology is
        c0 = -(model.K_lin @ self.theta0) @ sys.T
        minv = 1.0 / sys.m_r
        fault = np.zeros(1, dtype=np.int64)
        while True:
            arrays = bank.arrays(self.theta0)
            P0 = P
            status, P, s, nrec = _kernel.run(
                x, P, P_end, sys.n, s, *arrays, U, lu, lcap, usrc, scap,
                sys.rb, rb0, model.band, pattern,
                sr, ssign, smask, mode.drag_idx, mode.drag_cc, mode.l_drag, self.h,
                stride * unit, g0 * unit, rec_x, rec_p, self.acc, self.contact_levels,
                sys.K_lin, sys.C_lin, c0, minv,
                model.kb, model.cb, mode.rate, self.ddot, self.counts, banked, fault,
            )  # fmt: skip
            self.steps_taken += -(-(P - P0) // unit)
            rec_t.append((g0 + rec_p[:nrec]) * self.h)
            rec_s.append(rec_x[:nrec].copy())
            if status == 3:
                raise self.nonfinite(bank.systems[s], x, self.time(g0 * unit + P), int(fault[0]))
            if status != 2:
                break
            s = bank.add(self.system(pattern))
            banked = True
        return bank.systems[s], g0 * unit + P, status == 1, np.concatenate(rec_t), np.vstack(rec_s)

    def nonfinite(self, sys: System, x: np.ndarray, t: float, index: int) -> ModelError:
        """The error for a step at time t whose state entry ``index`` (of x, angles then
        speeds) went non-finite; −1: its energy terms, from the fastest coordinate."""
        n = sys.n
        if index < 0 or not n:
            with np.errstate(all="ignore"):
                i = int(np.argmax(np.abs(x[n:]))) if n else 0
            where = (
                f"the energy terms overflow; {_bodies(sys.topo.groups[i])} turns at "
                f"{abs(x[n + i]):.3g} rad/s"
                if n
                else "the energy terms overflow"
            )
        else:
            i = index % n
            where = ("speed of " if index >= n else "angle of ") + _bodies(sys.topo.groups[i])
        return ModelError(
            f"the run became non-finite at t = {t:.6g} s ({where})\n    hint: {_HINT}"
        )

    def overflow(self) -> ModelError:
        """The error for an overflow met outside the compiled loop (at an event, in the
        energies), at the last time the run reached."""
        if self.now is None:  # before the first step: name the fastest initial speed
            with np.errstate(all="ignore"):
                omega = self.initial_speeds()
                i = int(np.argmax(np.abs(omega)))
            return ModelError(
                f"the run became non-finite at t = {self.t_now:.6g} s, before its first step "
                f"(the fastest: body '{self.model.names[i]}' at {abs(omega[i]):.3g} rad/s)"
                f"\n    hint: {_HINT}"
            )
        sys, x = self.now
        with np.errstate(all="ignore"):
            bad = np.flatnonzero(~np.isfinite(x))
        index = int(bad[0]) if bad.size else -1
        return self.nonfinite(sys, x, self.t_now, index)

    def close(self, sys: System, seg_t: list, seg_x: list) -> None:
        """Store a stretch of one mode, expanded to every body."""
        X = np.vstack(seg_x)
        theta = X[:, : sys.n] @ sys.T.T + self.theta0
        omega = X[:, sys.n :] @ sys.T.T
        self.segments.append((np.concatenate(seg_t), theta, omega, self.label()))

    def label(self) -> str:
        on = sorted(set(self.ideal) | {k for k in self.locked if self.model.joints[k].element})
        return "+".join(on) or "-"

    def tick(self, t, duration):
        if not self.progress:
            return
        wall = _time.perf_counter() - self.t0_wall
        if wall > 1.0 and wall - self.last_print > 0.25:
            self.last_print = wall
            pct = 100 * t / duration
            bar = "#" * int(pct / 5)
            print(
                f"\rsimulating [{bar:<20}] {pct:5.1f} %  t = {t:.3f} s",
                end="",
                file=_sys.stderr,
                flush=True,
            )

    def initial_speeds(self) -> np.ndarray:
        model, sc = self.model, self.model.scenario
        omega = np.zeros(len(model.names))
        given = dict(sc.initial_speeds)
        t = model.transmission
        if set(given) == {t.input}:
            r = analyse_state(rigid_model(model.graph), sorted(set(sc.initial_engaged)))
            if r.is_drive and not r.idle:
                for name, mu in r.speeds.items():
                    omega[model.index[name]] = mu * given[t.input]
                return omega
        for name, value in given.items():
            omega[model.index[name]] = value
        return omega

    def stored_energy(self, theta, omega) -> float:
        model = self.model
        e = 0.5 * np.sum(model.m * omega**2) + 0.5 * theta @ model.K_lin @ theta
        d = model.Rb @ theta
        gap = np.maximum(np.abs(d) - model.band, 0.0)
        return float(e + 0.5 * np.sum(model.kb * gap**2))

    def result(self, sys, x) -> SimulationResult:
        model, sc = self.model, self.model.scenario
        t_all = np.concatenate([s[0] for s in self.segments])
        th_all = np.vstack([s[1] for s in self.segments])
        om_all = np.vstack([s[2] for s in self.segments])
        labels = [s[3] for s in self.segments]
        seg_index = np.concatenate([np.full(len(s[0]), i) for i, s in enumerate(self.segments)])
        t_out = np.arange(0.0, sc.duration + 0.5 / sc.sample_rate, 1.0 / sc.sample_rate)
        t_out = t_out[t_out <= sc.duration + 1e-12]
        order = np.argsort(t_all, kind="stable")
        t_s, th_s, om_s, seg_s = t_all[order], th_all[order], om_all[order], seg_index[order]
        theta = np.column_stack([np.interp(t_out, t_s, th_s[:, j]) for j in range(th_s.shape[1])])
        omega = np.column_stack([np.interp(t_out, t_s, om_s[:, j]) for j in range(om_s.shape[1])])
        pos = np.clip(np.searchsorted(t_s, t_out, side="right") - 1, 0, len(t_s) - 1)
        engaged = [labels[seg_s[p]] for p in pos]
        e0 = self.stored_initial
        e1 = self.stored_energy(*self.expand(sys, x))
        energy = {
            "source_work": float(self.acc[0]),
            "stored_initial": e0,
            "stored_final": e1,
            "damping": float(self.acc[1]),
            "clutch_slip": float(self.acc[2]),
            "friction": float(self.acc[4]),
            "drag": float(self.acc[3]),
            "impacts": float(self.impact),
        }
        energy["balance_error"] = energy["source_work"] - (
            e1
            - e0
            + energy["damping"]
            + energy["clutch_slip"]
            + energy["friction"]
            + energy["drag"]
            + energy["impacts"]
        )
        res = SimulationResult(
            t=t_out, bodies=list(model.names), theta=theta, omega=omega, engaged=engaged,
            events=self.events, phases=[], energy=energy,
            stats={"steps": self.steps_taken, "steps_tried": int(self.counts[0]),
                   "contact_changes": int(self.counts[1]), "systems": len(self.systems),
                   "events": len(self.events), "wall_s": _time.perf_counter() - self.t0_wall},
            input=model.transmission.input, output=model.transmission.output,
        )  # fmt: skip
        res.phases = phases(res, sc, self.events, [(0.0, np.zeros(5), 0.0), *self.marks])
        return res


def _bodies(group: tuple[str, ...]) -> str:
    """A coordinate named by its bodies."""
    if len(group) == 1:
        return f"body '{group[0]}'"
    return "bodies " + ", ".join(f"'{b}'" for b in group) + " (locked together)"


def _torque_corners(sc: Scenario) -> list[float]:
    """Times where a source torque has a corner (step, ramp ends): the run stops on them so
    the forcing, linear over each step, is exact there."""
    out = set()
    for spec in sc.torques:
        if isinstance(spec, StepTorque):
            out.add(spec.time)
        elif isinstance(spec, RampTorque):
            out.update((spec.start, spec.end))
    return sorted(t for t in out if 0 < t < sc.duration)


def phases(res: SimulationResult, sc: Scenario, events, marks) -> list[Phase]:
    """One summary per stretch between scheduled events; ``marks`` are the energy
    accumulators (and impact losses) at the start of the run and at each stop."""

    def clutch_energy_at(t: float) -> float:
        best = max((m for m in marks if m[0] <= t + 1e-9), key=lambda m: m[0])
        return float(best[1][2] + best[2])

    bounds = sorted({0.0, *[ev.time for ev in sc.schedule], sc.duration})
    out = []
    w_in, w_out = res.speed(res.input), res.speed(res.output)
    dt = 1.0 / sc.sample_rate
    for a, b in zip(bounds[:-1], bounds[1:]):
        sel = (res.t >= a) & (res.t <= b)
        if sel.sum() < 3:
            continue
        wi, wo = w_in[sel], w_out[sel]
        peak_o = np.max(np.abs(wo))
        steady = np.abs(wo) > 0.2 * peak_o if peak_o > 0 else np.zeros_like(wo, dtype=bool)
        ratio = float(np.median(wi[steady] / wo[steady])) if steady.any() else None
        applied = {d for t, kind, d in events if kind == "engage" and abs(t - a) < 1e-9}
        locks = [t for t, kind, d in events if kind == "lock" and d in applied and a <= t <= b]
        shift = (min(locks) - a) if locks else None
        end_energy = (
            float(res.energy["clutch_slip"] + res.energy["impacts"])
            if b >= sc.duration - 1e-9
            else clutch_energy_at(b)
        )
        energy_slip = end_energy - clutch_energy_at(a)
        jerk = np.gradient(np.gradient(wo, dt), dt) if len(wo) > 2 else np.zeros(1)
        idx = np.flatnonzero(sel)
        out.append(
            Phase(
                a,
                b,
                res.engaged[idx[len(idx) // 2]],
                ratio,
                float(np.max(np.abs(wi)) * 30 / np.pi),
                float(peak_o * 30 / np.pi),
                shift,
                energy_slip,
                float(np.max(np.abs(jerk))),
            )
        )
    return out


def simulate(sc: Scenario, t: Transmission, progress: bool = False) -> SimulationResult:
    """Run a scenario. A run whose numbers overflow (valid inputs, but a model that runs
    away or values past double precision) is a ModelError saying when and where, not a
    numpy warning and a result of nan."""
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        try:
            model = build_model(sc, t)
        except (FloatingPointError, OverflowError):
            raise ModelError(
                "the model's matrices are not finite: its inertias, stiffnesses or loads "
                f"overflow double precision\n    hint: {_HINT}"
            ) from None
        run = _Run(model, progress)
        try:
            return run.run()
        except (FloatingPointError, OverflowError):
            raise run.overflow() from None

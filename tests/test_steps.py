"""The step matrices of the time simulation (plantrain.dynamics.systems.System.levels).

The angles of a run reach hundreds of radians while the mesh deflections that decide
contact are 10⁻⁷ rad, so the matrices must move a rigid rotation without deflecting the
meshes, at every bisection level; and two steps of one level must be one step of the next.
Checked on the paper's underdrive (configs/paper_underdrive.yaml), ring 2 held, every mesh
in contact.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from plantrain.analysis.linalg import null_space
from plantrain.config.scenario import load_scenario
from plantrain.dynamics.expm import expm
from plantrain.dynamics.model import build_model
from plantrain.dynamics.systems import LockSet, System

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
LEVELS = 12


@pytest.fixture(scope="module")
def system():
    sc, tr = load_scenario(ROOT / "configs" / "paper_section4.yaml")
    model = build_model(sc, tr)
    lock_set = LockSet(model, frozenset({"C_ru2"}), frozenset())
    return System(model, lock_set, (1,) * len(model.band), 2e-4)


def _rigid_states(system):
    """x = [300 rad along each rigid mode; 0]: K·r = 0, so exp(A·τ)·x = x exactly."""
    n = system.n
    rigid = null_space(system.K, n)
    assert rigid.shape[1] >= 1
    return [np.concatenate([300.0 * r, np.zeros(n)]) for r in rigid.T]


def test_a_rigid_rotation_deflects_no_mesh(system):
    """Every level's Φ must keep the mesh deflections of a rigid rotation below 1e-13 m
    (about 4e-15 m is what rounding leaves)."""
    steps = system.levels(LEVELS)
    n = system.n
    for x in _rigid_states(system):
        for k in range(LEVELS + 1):
            xn = steps[k, :, : 2 * n] @ x
            deflection = system.rb @ xn[:n] - system.rb @ x[:n]
            assert np.abs(deflection).max() < 1e-13, (k, np.abs(deflection).max())
            assert np.abs(xn[n:]).max() < 1e-7, k  # speed from rounding a 300-rad angle: 1e-8


def test_squaring_phi_itself_would_deflect_the_meshes(system):
    """The same check on Φ squared up as a whole matrix in (θ, θ̇) from expm at the finest
    step: its deflections exceed 1e-12 m (1.5e-11 m here, about 15 mN of mesh force), so the
    test above tells the two apart."""
    n = system.n
    tau = system.h / 2**LEVELS
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -system.K / system.m_r[:, None]
    A[n:, n:] = -system.C / system.m_r[:, None]
    phi = expm(A * tau)
    for _ in range(LEVELS):
        phi = phi @ phi
    worst = max(
        np.abs(system.rb @ (phi @ x)[:n] - system.rb @ x[:n]).max() for x in _rigid_states(system)
    )
    assert worst > 1e-12, worst


def test_two_steps_of_a_level_are_one_of_the_level_above(system):
    """Stepping a state with forcing linear in time twice at level k+1 equals once at level
    k, to 1e-12 of the state's size, for states with deflections and speeds."""
    steps = system.levels(LEVELS)
    n = system.n
    rng = np.random.default_rng(3)
    x = np.concatenate([1e-6 * rng.standard_normal(n), rng.standard_normal(n)])
    u0, u1 = rng.standard_normal(n), rng.standard_normal(n)
    um = (u0 + u1) / 2
    for k in (0, 4, LEVELS - 1):
        one = steps[k] @ np.concatenate([x, u0, u1])
        half = steps[k + 1] @ np.concatenate([x, u0, um])
        two = steps[k + 1] @ np.concatenate([half, um, u1])
        scale = np.concatenate(
            [np.full(n, np.abs(one[:n]).max()), np.full(n, np.abs(one[n:]).max())]
        )
        assert np.all(np.abs(one - two) <= 1e-12 * scale), k

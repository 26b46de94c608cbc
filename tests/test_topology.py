"""Clutch-state reduction of the ev-mst preset, checked against linear algebra done here.

References: the congruence Tᵀ·X·T computed in the test, Cholesky and eigenvalues for
definiteness, and the rank of the constraint rows [R; D]·T (K = Rᵀ W R + Dᵀ W D with W > 0
has the same null space as [R; D]) for the number of rigid-body modes.
"""

import numpy as np
import pytest

import plantrain as pt
from plantrain import structure


@pytest.fixture(scope="module")
def t():
    return pt.load("ev-mst").transmission


@pytest.fixture(scope="module")
def g(t):
    return structure.build_graph(t)


@pytest.fixture(scope="module")
def full(g):
    return structure.assemble(g)


def row_sums_ok(topo):
    """Held bodies have a zero row of T; every other row has exactly one 1."""
    held = [topo.full.index(n) for n in topo.held]
    free = [i for i in range(len(topo.full)) if i not in held]
    assert set(np.unique(topo.T)) <= {0.0, 1.0}
    assert np.all(topo.T[held] == 0)
    assert np.all(topo.T[free].sum(axis=1) == 1)


def test_two_ring_brakes_hold_two_rings(g):
    """C_ru1 + C_ro1: 14 coordinates, ru1 and ro1 held (zero rows of T)."""
    topo = structure.merge(g, ["C_ru1", "C_ro1"])
    assert len(topo.coordinates) == 14 and topo.T.shape == (16, 14)
    assert set(topo.held) == {"ru1", "ro1"}
    row_sums_ok(topo)


def test_carrier_clutch_merges_its_sun_and_carrier(t, g):
    """C_cu: 15 coordinates, one group = the preset's clutch pair (a sun and a carrier)."""
    pair = {c.id: set(c.between) for c in t.clutches}["C_cu"]
    kinds = {b.id: b.kind for b in t.bodies}
    assert sorted(kinds[b] for b in pair) == ["carrier", "sun"]
    topo = structure.merge(g, ["C_cu"])
    assert len(topo.coordinates) == 15 and topo.held == ()
    assert [set(grp) for grp in topo.groups if len(grp) > 1] == [pair]
    row_sums_ok(topo)


STATES = list(structure.states(structure.build_graph(pt.load("ev-mst").transmission)))


def test_states_are_all_64_subsets():
    """2^6 distinct subsets of the six shift elements."""
    assert len(STATES) == 64 and len({frozenset(s) for s in STATES}) == 64


@pytest.mark.parametrize("engaged", STATES, ids=lambda s: "+".join(s) or "none")
def test_reduced_matrices_in_every_state(g, full, engaged):
    """Tᵀ X T by hand; symmetric; M > 0; K ≥ 0 with n − rank([R; D]·T) zero eigenvalues."""
    topo = structure.merge(g, engaged)
    red = structure.reduce(full, topo)
    T = topo.T
    row_sums_ok(topo)
    for got, X in ((red.M, full.M), (red.C, full.C), (red.K, full.K)):
        np.testing.assert_allclose(got, T.T @ X @ T, rtol=1e-12, atol=1e-12 * np.abs(X).max())
        np.testing.assert_allclose(got, got.T, rtol=0, atol=1e-12 * np.abs(X).max())
    np.linalg.cholesky(red.M)
    w = np.linalg.eigvalsh(red.K)
    tol = 1e-9 * np.abs(w).max()
    assert w.min() >= -tol
    n = T.shape[1]
    rigid = n - np.linalg.matrix_rank(np.vstack([full.R, full.D]) @ T)
    assert np.sum(np.abs(w) <= tol) == rigid


def test_unknown_element_raises(g):
    """An id that is no clutch or brake is a TopologyError, not silently ignored."""
    with pytest.raises(pt.TopologyError):
        structure.merge(g, ["C_ru1", "C_xx"])


def test_individual_planets_lump_back(t, full):
    """24 coordinates (each planet three times); Pᵀ K P with the lumping map P = lumped K.

    P sends every copy of a planet to the lumped planet, every other body to itself, so
    Pᵀ K P sums the three copies' rows and columns; M and C must lump the same way.
    """
    ind = structure.assemble(structure.build_graph(t, planets="individual"))
    assert len(ind.coordinates) == 16 + 4 * 2
    planets = {b.id for b in t.bodies if b.kind == "planet"}
    lumped = {name: name.split(".")[0] for name in ind.coordinates}
    assert sorted(lumped.values()) == sorted(
        [n for n in full.coordinates for _ in range(3 if n in planets else 1)]
    )
    P = np.zeros((len(ind.coordinates), 16))
    for i, name in enumerate(ind.coordinates):
        P[i, full.coordinates.index(lumped[name])] = 1.0
    for X_ind, X in ((ind.K, full.K), (ind.C, full.C), (ind.M, full.M)):
        np.testing.assert_allclose(P.T @ X_ind @ P, X, rtol=1e-12, atol=1e-12 * np.abs(X).max())

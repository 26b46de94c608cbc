"""The matrix exponential against scipy's, on the kind of matrices the simulation builds."""

import math

import numpy as np
import pytest
import scipy.linalg

from plantrain.dynamics.expm import expm, expm_minus_identity

pytestmark = pytest.mark.kernel  # runs the compiled dynamics kernel (tests/conftest.py)


@pytest.mark.parametrize("scale", [0.0, 1e-3, 1.0, 30.0, 300.0])
def test_expm_matches_scipy(scale):
    """Stable matrices (oscillating, decaying), as the step matrices are."""
    rng = np.random.default_rng(1)
    S, Q = rng.standard_normal((2, 12, 12))
    A = scale * (S - S.T - 0.05 * Q @ Q.T)
    assert np.all(np.isfinite(scipy.linalg.expm(A)))
    np.testing.assert_allclose(expm(A), scipy.linalg.expm(A), rtol=1e-10, atol=1e-12)


def test_expm_of_an_oscillator_is_a_rotation():
    w, h = 1.0e5, 1.0e-4  # a stiff mesh mode over one step: ω·h = 10
    A = np.array([[0.0, 1.0], [-(w**2), 0.0]]) * h
    expected = np.array([[np.cos(w * h), np.sin(w * h) / w], [-w * np.sin(w * h), np.cos(w * h)]])
    np.testing.assert_allclose(expm(A), expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("wh", [1e-8, 1e-5, 1e-2, 0.2, 0.9, 2.0, 10.0])
def test_expm_minus_identity_keeps_its_digits(wh):
    """exp(A) − I of an oscillator step in balanced variables (ω·θ, θ̇), elementwise to
    1e-12 relative, across every Padé degree; cos(ωh) − 1 = −2 sin²(ωh/2) is written so that
    it does not cancel either. Taken as exp(A) − I, the diagonal keeps no digit at ωh = 1e-8."""
    A = np.array([[0.0, 1.0], [-1.0, 0.0]]) * wh
    c1 = -2.0 * np.sin(wh / 2) ** 2
    expected = np.array([[c1, np.sin(wh)], [-np.sin(wh), c1]])
    np.testing.assert_allclose(expm_minus_identity(A), expected, rtol=1e-12, atol=0)
    if wh < 1e-7:
        assert np.all(np.diag(expm(A) - np.eye(2)) == 0.0)  # what the subtraction leaves


def test_expm_minus_identity_of_a_damped_forced_step():
    """The augmented matrix the simulation exponentiates (a damped oscillator with forcing
    linear over the step): E's blocks against the closed form of a first-order system
    ẋ = −a·x + u, whose exp(−a·h) − 1 = expm1(−a·h) and forcing weights are known."""
    a, h = 3.0e4, 1e-9
    Z = np.array([[-a * h, h, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    E = expm_minus_identity(Z)
    z = -a * h
    # ∫₀ʰ e^{−a(h−s)} ds / h and ∫₀ʰ e^{−a(h−s)} s/h ds / h, as series in z (|z| = 3e-5)
    g1 = sum(z**k / math.factorial(k + 1) for k in range(8))
    g2 = sum(z**k / math.factorial(k + 2) for k in range(8))
    np.testing.assert_allclose(E[0, 0], np.expm1(z), rtol=1e-14)
    np.testing.assert_allclose(E[0, 1], h * g1, rtol=1e-14)
    np.testing.assert_allclose(E[0, 2], h * g2, rtol=1e-14)

"""Slider-crank kinematics: the thesis' closed forms (eqs. 1-9) and finite differences."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.kinetostatic.kinematics import slider_crank

R, L = 0.045, 0.150  # Thesis Table 4: crank throw and rod length [m].
THETA = np.linspace(-2 * np.pi, 2 * np.pi, 721)


def test_centric_matches_thesis_closed_forms():
    lam = R / L
    s, c = np.sin(THETA), np.cos(THETA)
    root = np.sqrt(1 - lam**2 * s**2)
    kin = slider_crank(THETA, R, L)
    # Same formulas in another arrangement: only round-off separates them.
    assert_allclose(kin.u, R * (1 - c) + L * (1 - root), atol=1e-15)
    assert_allclose(kin.du, R * (s + lam * s * c / root), atol=1e-15)
    assert_allclose(kin.ddu, R * (c + lam * (1 - 2 * s**2 + lam**2 * s**4) / root**3), atol=1e-15)
    assert_allclose(kin.sin_beta, lam * s, atol=1e-15)


@pytest.mark.parametrize("offset", [0.0, 0.012, -0.02])
def test_derivatives_match_finite_differences(offset):
    h = 1e-5  # Central differences: error ~ h^2 * u''' ~ 1e-10 m, round-off ~ 1e-16 / h.
    kin = slider_crank(THETA, R, L, offset)
    plus, minus = slider_crank(THETA + h, R, L, offset), slider_crank(THETA - h, R, L, offset)
    assert_allclose(kin.du, (plus.u - minus.u) / (2 * h), atol=1e-9)
    assert_allclose(kin.ddu, (plus.du - minus.du) / (2 * h), atol=1e-9)


def test_offset_travel_spans_the_stroke_and_starts_at_zero():
    e = 0.01
    kin = slider_crank(np.linspace(0, 2 * np.pi, 200001), R, L, e)
    stroke = np.sqrt((L + R) ** 2 - e**2) - np.sqrt((L - R) ** 2 - e**2)
    assert_allclose(kin.u.min(), 0.0, atol=1e-12)
    assert_allclose(kin.u.max(), stroke, rtol=1e-9)
    # True TDC of a desaxe crank lies at asin(e / (l + r)).
    assert_allclose(np.linspace(0, 2 * np.pi, 200001)[np.argmin(kin.u)], np.arcsin(e / (L + R)), atol=1e-4)

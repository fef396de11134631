"""Compound pendulum (slender rod pinned at one end) against the exact large-amplitude period."""

import numpy as np
from numpy.testing import assert_allclose
from scipy.special import ellipk

from engines.mbs import simulate

from .mbs_models import pendulum

THETA0 = np.radians(60.0)  # release angle from the downward vertical
LENGTH, MASS, GRAVITY = 1.0, 1.0, 9.81


def exact_period():
    """T = 4 K(k^2) / w0, k = sin(theta0 / 2), w0^2 = m g d / (J_c + m d^2), d = L / 2."""
    d = 0.5 * LENGTH
    w0 = np.sqrt(MASS * GRAVITY * d / (MASS * LENGTH**2 / 12.0 + MASS * d**2))
    return 4.0 * ellipk(np.sin(0.5 * THETA0) ** 2) / w0


def upward_crossings(t, x):
    """Times where x crosses zero upwards, by linear interpolation."""
    k = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    return t[k] - x[k] * (t[k + 1] - t[k]) / (x[k + 1] - x[k])


def energy(res):
    q, v = res.q, res.v
    inertia = MASS * LENGTH**2 / 12.0
    kinetic = 0.5 * MASS * (v[:, 0] ** 2 + v[:, 1] ** 2) + 0.5 * inertia * v[:, 2] ** 2
    return kinetic + MASS * GRAVITY * q[:, 1]


def test_period_against_elliptic_integral():
    """At 400 steps per period the generalized-alpha period error is O((w h)^2) (linear estimate
    (w h)^2 / 12 = 2e-5; measured 4.6e-5 for this 60-degree swing, 1.8e-4 at 200 steps), and the
    crossing interpolation is exact to O(h^3) where the angle's curvature vanishes. Bound: 1e-4."""
    period = exact_period()
    res = simulate(
        pendulum(THETA0), 10 * period, period / 400, rho_inf=1.0, path="numpy", project_velocities=True
    )
    assert res.status == "success", res.message
    angle = res.coordinate("rod") + np.pi / 2
    crossings = upward_crossings(res.t, angle)
    assert len(crossings) == 10
    measured = np.mean(np.diff(crossings))
    assert_allclose(measured, period, rtol=1e-4)


def _energy_deviation(steps_per_period, periods=10):
    period = exact_period()
    res = simulate(
        pendulum(THETA0), periods * period, period / steps_per_period, rho_inf=1.0, path="numpy",
        project_velocities=True,
    )
    assert res.status == "success", res.message
    swing = MASS * GRAVITY * 0.5 * LENGTH * (1 - np.cos(THETA0))
    return np.abs(energy(res) - energy(res)[0]) / swing


def test_energy_bounded_without_numerical_damping():
    """rho_inf = 1 with velocity projection (see ``generalized_alpha``): over 10 periods the energy
    error stays below 1e-3 of the swing energy at 200 steps per period (measured 6e-4) and is a
    discretisation error, not an instability: it falls as h^2 (x0.19 measured, bound x0.3)."""
    coarse = _energy_deviation(200)
    fine = _energy_deviation(400)
    assert coarse.max() < 1e-3
    assert fine.max() < 0.3 * coarse.max()


def test_numerical_damping_dissipates():
    """rho_inf < 1 may only lose energy (the scheme is dissipative), never gain."""
    period = exact_period()
    res = simulate(pendulum(THETA0), 5 * period, period / 50, rho_inf=0.5, path="numpy")
    e = energy(res)
    assert e[-1] < e[0]

"""Thesis 5.1: single-cylinder slider-crank without gas force, flywheel or gravity.

Reference: eq. 17, ``w(phi) = w0 sqrt(J_eff(0) / J_eff(phi))``, ``J_eff = J + m u'(phi)^2``, with
w0 chosen so that the 720-degree cycle takes 2 * 60 / 4000 s.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.optimize import brentq

from engines.mbs import simulate

from .compiled_path import requires_compiled
from .mbs_models import CRANK_INERTIA, CRANK_RADIUS, PISTON_MASS, ROD_LENGTH, RPM, slider_crank

LAM = CRANK_RADIUS / ROD_LENGTH
REV_TIME = 60.0 / RPM  # nominal time of one revolution [s]


def du(phi):
    """u'(phi) [m/rad]."""
    s = np.sin(phi)
    return CRANK_RADIUS * (s + LAM * s * np.cos(phi) / np.sqrt(1 - LAM**2 * s**2))


def ddu(phi):
    """u''(phi) [m/rad^2]."""
    s = np.sin(phi)
    return CRANK_RADIUS * (np.cos(phi) + LAM * (1 - 2 * s**2 + LAM**2 * s**4) / (1 - LAM**2 * s**2) ** 1.5)


def j_eff(phi):
    return CRANK_INERTIA + PISTON_MASS * du(phi) ** 2


def omega_exact(phi, w0):
    return w0 * np.sqrt(j_eff(0.0) / j_eff(phi))


def initial_speed():
    """w0 with cycle time T(w0) = int_0^{4 pi} dphi / w(phi) = 2 * 60 / N (eq. 53)."""
    shape = quad(lambda p: np.sqrt(j_eff(p) / j_eff(0.0)), 0.0, 4 * np.pi, limit=200)[0]
    target = 2 * 60.0 / RPM
    nominal = 2 * np.pi * RPM / 60.0
    return brentq(lambda w0: shape / w0 - target, 0.5 * nominal, 2.0 * nominal, xtol=1e-13, rtol=1e-15)


W0 = initial_speed()


def speed_error(steps_per_rev, revolutions=1.0, **kwargs):
    res = simulate(slider_crank(W0), revolutions * REV_TIME, REV_TIME / steps_per_rev, **kwargs)
    assert res.status == "success", res.message
    phi, w = res.coordinate("crank"), res.velocity("crank")
    return np.max(np.abs(w / omega_exact(phi, W0) - 1.0)), res


def test_speed_against_eq17_at_400_steps_per_rev():
    """Thesis 5.1.2 found < 1e-5; the issue asks <= 1.2e-5 over a full 720-degree cycle."""
    err, res = speed_error(400, revolutions=2.0, path="numpy")
    assert err <= 1.2e-5
    assert res.t[-1] == pytest.approx(2 * REV_TIME, rel=1e-12)


def test_second_order_convergence():
    """Errors over 100..1600 steps/rev fall as h^2: fitted slope -2 +- 0.15, and every doubling of
    the step count cuts the error by 4 +- 25 % (the Newton tolerance sits ~100x below the finest)."""
    counts = np.array([100, 200, 400, 800, 1600])
    errors = np.array([speed_error(n, path="numpy")[0] for n in counts])
    slope = np.polyfit(np.log(counts), np.log(errors), 1)[0]
    assert abs(slope + 2.0) < 0.15, (slope, errors)
    assert_allclose(errors[:-1] / errors[1:], 4.0, rtol=0.25)


def test_free_forces():
    """Vertical bearing reaction = -m d2u/dt2 (force on the crank), horizontal free force ~ 0.

    Analytic free force ``m (u'' w^2 + u' dw/dt)`` with ``dw/dt = -w^2 m u' u'' / J_eff`` from eq. 17.
    Tolerance: 3e-4 of the amplitude (5570 N). The index-3 multipliers converge as h^2 (measured:
    the error falls 4x per halving of h) but with a larger constant than the speed: an error that
    alternates from step to step, 2.2e-4 of the amplitude after the first step at 400 steps/rev,
    damped by rho_inf per step, over a smooth part of 1.1e-4.
    """
    _, res = speed_error(400, revolutions=2.0, path="numpy")
    phi = res.coordinate("crank")
    w = omega_exact(phi, W0)
    dw_dt = -(w**2) * PISTON_MASS * du(phi) * ddu(phi) / j_eff(phi)
    free_force = PISTON_MASS * (ddu(phi) * w**2 + du(phi) * dw_dt)
    amplitude = np.max(np.abs(free_force))
    assert amplitude == pytest.approx(PISTON_MASS * CRANK_RADIUS * W0**2 * (1 + LAM), rel=1e-12)
    bearing = res.reaction("bearing")
    assert_allclose(-bearing.fy, free_force, atol=3e-4 * amplitude)
    mount = res.reaction("mount")  # force of ground on the block; the block pushes ground with -mount
    assert_allclose(-mount.fy, free_force, atol=3e-4 * amplitude)
    # Horizontal free force: the side force of the piston is balanced at the main bearing (5.1.2).
    assert np.max(np.abs(mount.fx)) < 1e-7
    # Rod: in the joint axes (along the rod) the tension is the only force, no transverse part.
    rod = res.reaction("rod")
    assert np.max(np.abs(rod.fy_joint)) < 1e-6 * amplitude


@pytest.mark.parametrize("path", ["numpy", pytest.param("compiled", marks=requires_compiled)])
def test_recovered_multipliers_remove_the_index_3_reaction_error(path):
    """``recover_multipliers=True``: the reactions from the index-1 equations at the stored positions
    carry only the position and velocity error of the scheme (speed error ~1e-5 of W0; measured 1.0e-5
    of the free-force amplitude), not the index-3 multiplier error (2.2e-4 of the amplitude above)."""
    res = simulate(slider_crank(W0), 2 * REV_TIME, REV_TIME / 400, path=path, recover_multipliers=True)
    assert res.status == "success" and res.path == path
    phi = res.coordinate("crank")
    w = omega_exact(phi, W0)
    dw_dt = -(w**2) * PISTON_MASS * du(phi) * ddu(phi) / j_eff(phi)
    free_force = PISTON_MASS * (ddu(phi) * w**2 + du(phi) * dw_dt)
    amplitude = np.max(np.abs(free_force))
    assert_allclose(-res.reaction("mount").fy, free_force, atol=3e-5 * amplitude)
    assert_allclose(res.velocity("crank"), w, rtol=2e-5)  # projected: 1.3e-5 (raw: 1.2e-5)
    assert np.max(np.abs(res.reaction("mount").fx)) < 1e-7

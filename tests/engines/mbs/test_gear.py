"""The gear constraint ``theta_i - ratio theta_j - theta0 = 0`` against closed forms, on both paths.

Two disks on bearings to ground, disk i geared to disk j (i turns ``ratio`` times as fast as j):

- a constant moment M on disk j: the reduced inertia is ``J_j + ratio^2 J_i``, so
  ``alpha_j = M / (J_j + ratio^2 J_i)``, ``alpha_i = ratio alpha_j``, and the gear's moment on disk i is
  ``J_i alpha_i``. Generalized-alpha integrates a constant acceleration exactly (q quadratic in t), so the
  angles agree with the closed form to the Newton tolerance;
- disk j on a torsional spring k to ground: one mode of ``w = sqrt(k / (J_j + ratio^2 J_i))``; the simulated
  period against it within the scheme's own period error at that step (``engines.cranktrain_mbs.accuracy``).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.cranktrain_mbs.accuracy import period_error
from engines.mbs import (
    GROUND,
    GearJoint,
    Moment,
    MultibodySystem,
    RevoluteJoint,
    RigidBody,
    RotationalSpringDamper,
    simulate,
)

from .compiled_path import requires_compiled

J_I, J_J = 0.03, 0.2  # kg m^2
MOMENT = 7.0  # Nm on disk j


def geared_disks(ratio, omega_j=3.0, spring=0.0, theta_j=0.0):
    s = MultibodySystem()
    s.add_body(RigidBody("i", mass=1.0, inertia=J_I, x=0.3, theta=ratio * theta_j + 0.4, omega=ratio * omega_j))
    s.add_body(RigidBody("j", mass=1.0, inertia=J_J, theta=theta_j, omega=omega_j))
    s.add_joint(RevoluteJoint("bearing_i", body_i="i", body_j=GROUND, point_j=(0.3, 0.0)))
    s.add_joint(RevoluteJoint("bearing_j", body_i="j", body_j=GROUND))
    s.add_joint(GearJoint("gear", body_i="i", body_j="j", ratio=ratio))
    if spring:
        s.add_force(RotationalSpringDamper("spring", body_i=GROUND, body_j="j", stiffness=spring, free_angle=0.0))
    else:
        s.add_force(Moment("drive", body="j", value=MOMENT))
    return s


@pytest.mark.parametrize("ratio", [1.0, -1.0, 2.0, -2.0, 0.5])
def test_geared_disks_accelerate_with_the_reduced_inertia(ratio):
    t_end, h = 0.5, 1e-3
    sim = simulate(geared_disks(ratio), t_end, h, path="numpy", recover_multipliers=True)
    assert sim.success
    alpha_j = MOMENT / (J_J + ratio**2 * J_I)
    t = sim.t
    assert_allclose(sim.coordinate("j"), 3.0 * t + 0.5 * alpha_j * t**2, atol=1e-10)
    assert_allclose(sim.coordinate("i"), 0.4 + ratio * (3.0 * t + 0.5 * alpha_j * t**2), atol=1e-10)
    assert_allclose(sim.a[:, sim.assembly.coordinate_index[("i", "theta")]], ratio * alpha_j, rtol=1e-9)
    assert_allclose(sim.reaction("gear").moment, J_I * ratio * alpha_j, rtol=1e-9)  # the gear's moment on disk i
    # on disk j it exerts -ratio times that (it passes the power on, keeps none): J_j alpha_j = M - ratio M_gear
    assert_allclose(J_J * alpha_j, MOMENT - ratio * sim.reaction("gear").moment, rtol=1e-9)


@pytest.mark.parametrize("ratio", [-2.0, 3.0])
def test_geared_oscillator_has_the_reduced_natural_frequency(ratio):
    k = 500.0
    w = math.sqrt(k / (J_J + ratio**2 * J_I))
    period = 2.0 * math.pi / w
    h = period / 200
    sim = simulate(geared_disks(ratio, omega_j=0.0, spring=k, theta_j=0.1), 3 * period, h, path="numpy", rho_inf=1.0)
    theta = sim.coordinate("j")
    downs = np.flatnonzero((theta[:-1] > 0) & (theta[1:] <= 0))  # downward zero crossings
    crossings = [sim.t[d] + theta[d] / (theta[d] - theta[d + 1]) * h for d in downs]
    simulated = float(np.mean(np.diff(crossings)))
    expected = period * (1.0 + period_error(w * h, 1.0))
    assert simulated == pytest.approx(expected, rel=1e-5)
    assert_allclose(sim.coordinate("i") - ratio * theta, 0.4, atol=1e-10)


def test_gear_needs_a_nonzero_ratio():
    with pytest.raises(ValueError, match="ratio"):
        GearJoint("gear", body_i="i", body_j="j", ratio=0.0)


@requires_compiled
@pytest.mark.parametrize("spring", [0.0, 500.0])
def test_compiled_path_equals_numpy_path(spring):
    a = simulate(geared_disks(-2.0, spring=spring), 0.3, 1e-3, path="numpy", recover_multipliers=True)
    b = simulate(geared_disks(-2.0, spring=spring), 0.3, 1e-3, path="compiled", recover_multipliers=True)
    assert b.path == "compiled" and a.success and b.success
    assert_allclose(b.q, a.q, atol=1e-12)
    assert_allclose(b.v, a.v, atol=1e-9)
    assert_allclose(b.reaction("gear").moment, a.reaction("gear").moment, atol=1e-9)

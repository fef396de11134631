"""Four-bar linkage: constraint drift over 10 s, and static reactions against the applied loads."""

import numpy as np
from numpy.testing import assert_allclose

from engines.mbs import GROUND, AngularVelocityDriver, Moment, simulate

from .mbs_models import FOUR_BAR, four_bar


def test_constraint_residual_stays_below_1e_10():
    """Index 3: positions satisfy g = 0 at every step to the Newton tolerance (1e-12 m)."""
    system = four_bar(crank_speed=20.0)
    res = simulate(system, 10.0, 2e-3, rho_inf=0.9, path="numpy")
    assert res.status == "success", res.message
    asm = system.assemble()
    residual = max(np.max(np.abs(asm.constraints(q, t)[0])) for t, q in zip(res.t, res.q, strict=True))
    assert residual < 1e-10
    assert np.ptp(res.coordinate("crank")) > 2 * np.pi  # the crank really turns over


TOL = 1e-6  # relative equilibrium tolerance, see test_static_reactions_balance_the_loads


def test_static_reactions_balance_the_loads():
    """Crank locked by a zero-speed driver, gravity and a moment on the rocker. Static: the
    ground reactions (A, D) balance the weights, and their moments about A plus the driver moment
    balance the weights' moments and the applied moment. Equilibrium holds up to the Newton
    tolerance: 1e-12 m on positions is ~1e-12 / beta' = 3e-6 m/s^2 on accelerations, i.e. ~1e-5 N
    on 4.5 kg, 2e-7 of the weight (44 N); the bound 1e-6 of the weight covers it (measured 1e-9)."""
    system = four_bar()
    system.add_joint(AngularVelocityDriver("lock", body_i="crank", body_j=GROUND, omega=0.0))
    system.add_force(Moment("load", body="rocker", value=2.5))
    res = simulate(system, 0.05, 1e-3, path="numpy")
    assert res.status == "success", res.message
    g = 9.81
    masses = {"crank": 1.0, "coupler": 2.0, "rocker": 1.5}
    assert_allclose(res.v, 0.0, atol=1e-9)  # 1e-12 m per 1e-3 s step
    A, D, lock = res.reaction("A"), res.reaction("D"), res.reaction("lock")
    weight = g * sum(masses.values())
    assert_allclose(A.fx + D.fx, 0.0, atol=TOL * weight)
    assert_allclose(A.fy + D.fy, weight, rtol=TOL)
    # Moments about A = (0, 0): reaction of D acts at (d, 0); weights at the centres of mass.
    d = FOUR_BAR["ground"]
    weight_moment = sum(-masses[b] * g * res.coordinate(b, "x") for b in masses)
    total = d * D.fy + A.moment + D.moment + lock.moment + weight_moment + 2.5
    assert_allclose(total, 0.0, atol=TOL * weight)
    # The pin B hands equal and opposite forces to crank and coupler: the crank's free body
    # (A, B, lock, weight) balances on its own.
    B = res.reaction("B")
    assert_allclose(A.fx + B.fx, 0.0, atol=TOL * weight)
    assert_allclose(A.fy + B.fy, masses["crank"] * g, rtol=TOL)

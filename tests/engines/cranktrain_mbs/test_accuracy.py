"""The step choice from the modes: generalized-alpha's period error in closed form against a free vibration."""

import math

import numpy as np
import pytest

from engines.cranktrain_mbs.accuracy import (
    PERIOD_ERROR_BOUND,
    choose_steps,
    discrete_mode,
    highest_mode,
    omega_h_for,
    period_error,
    period_error_coefficient,
)
from engines.mbs import GROUND, MultibodySystem, RevoluteJoint, RigidBody, RotationalSpringDamper, simulate
from engines.presets import preset

J1, J2, STIFFNESS = 1.006, 0.006, 400000.0  # the two-cylinder shaft of thesis Figure 40 (1303.36 Hz)


def free_twist(step_s: float, rho_inf: float, periods: int = 12):
    """Two inertias on a spring, integrated by engines.mbs: (the step it took, twist samples)."""
    s = MultibodySystem()
    s.add_body(RigidBody("a", mass=1.0, inertia=J1, omega=-J2 / (J1 + J2)))
    s.add_body(RigidBody("b", mass=1.0, inertia=J2, omega=J1 / (J1 + J2)))
    s.add_joint(RevoluteJoint("ja", body_i="a", body_j=GROUND))
    s.add_joint(RevoluteJoint("jb", body_i="b", body_j=GROUND))
    s.add_force(RotationalSpringDamper("k", body_i="a", body_j="b", stiffness=STIFFNESS))
    exact = 2 * math.pi / math.sqrt(STIFFNESS * (1 / J1 + 1 / J2))
    n = math.ceil(periods * exact / step_s)
    sim = simulate(s, n * step_s, step_s, rho_inf=rho_inf, path="numpy")
    return float(np.mean(np.diff(sim.t))), sim.coordinate("b") - sim.coordinate("a")


def prony_root(x: np.ndarray) -> complex:
    """The oscillatory root of the order-3 linear recurrence that the samples obey (least squares): the
    one-step map of generalized-alpha has three eigenvalues, so q_n+3 = c1 q_n+2 + c2 q_n+1 + c3 q_n exactly."""
    a = np.column_stack([x[2:-1], x[1:-2], x[:-3]])
    c, *_ = np.linalg.lstsq(a, x[3:], rcond=None)
    roots = np.roots([1.0, -c[0], -c[1], -c[2]])
    return complex(roots[np.argmax(roots.imag)])


@pytest.mark.parametrize("rho_inf", [1.0, 0.9, 0.5])
@pytest.mark.parametrize("steps_per_rev", [100, 400, 1600])
def test_closed_form_period_error_equals_the_integrated_free_vibration(rho_inf, steps_per_rev):
    """The eigenvalues of the 3x3 step map against the period and decay the integrator really produces
    (measured agreement ~1e-13: the samples obey the recurrence to the Newton tolerance)."""
    omega = math.sqrt(STIFFNESS * (1 / J1 + 1 / J2))
    h, twist = free_twist(60.0 / 4000.0 / steps_per_rev, rho_inf)
    root = prony_root(twist)
    theta = math.atan2(root.imag, root.real)
    theory = discrete_mode(omega * h, rho_inf)
    assert omega * h / theta - 1.0 == pytest.approx(theory.period_error, rel=1e-6, abs=1e-9)
    assert abs(root) ** (2 * math.pi / theta) == pytest.approx(theory.amplitude_ratio_per_period, abs=1e-9)


def test_period_error_numbers_and_series():
    """The issue's 11.65 % at 100 steps/rev (1303 Hz, 4000 rpm, rho_inf 0.9); thesis 5.4.10: ~5 % at 180, ~2 % at
    400 (ours: 3.8 %, 0.79 %); the leading-order term 1/12 + 3 (alpha_f - alpha_m)^2 / 8 (1/12: trapezoidal)."""
    omega_rev = 2 * math.pi * 1303.3641 * 60.0 / 4000.0  # rad of the mode per revolution
    assert period_error(omega_rev / 100, 0.9) == pytest.approx(0.11652, abs=5e-5)
    assert period_error(omega_rev / 180, 0.9) == pytest.approx(0.03814, abs=5e-5)
    assert period_error(omega_rev / 400, 0.9) == pytest.approx(0.00791, abs=5e-5)
    for rho in (1.0, 0.9, 0.5, 0.0):
        small = 1e-2
        assert period_error(small, rho) / small**2 == pytest.approx(period_error_coefficient(rho), rel=1e-3)
    assert period_error_coefficient(1.0) == pytest.approx(1 / 12)
    assert period_error(omega_h_for(PERIOD_ERROR_BOUND, 0.9), 0.9) == pytest.approx(PERIOD_ERROR_BOUND, rel=1e-9)


def test_auto_steps_and_the_warning_for_a_coarse_step():
    """thesis-4cyl-gas: highest mode 2342 Hz with the crank's own inertia (Frahme: 2249 Hz); auto resolves it to
    the bound; 100 steps/rev is honoured with a warning naming the mode, its steps per period and its error."""
    spec = preset("thesis-4cyl-gas")
    frequency, name = highest_mode(spec)
    assert frequency == pytest.approx(2342.07, abs=0.05) and "mode 3" in name
    auto = choose_steps(spec, "auto", spec.speed_rpm, 0.9)
    assert auto.warning == "" and auto.period_error <= PERIOD_ERROR_BOUND
    assert auto.steps_per_rev == 1282
    coarse = choose_steps(spec, 100, spec.speed_rpm, 0.9)
    assert coarse.steps_per_rev == 100
    assert "torsional mode 3 (2342 Hz)" in coarse.warning and "2.8 steps per period" in coarse.warning
    assert "expected period error" in coarse.warning
    assert choose_steps(spec, 2000, spec.speed_rpm, 0.9).warning == ""
    # a stiffer shaft raises the frequency by the square root of the factor
    assert choose_steps(spec, "auto", spec.speed_rpm, 0.9, stiffness_factor=4.0).frequency_hz == pytest.approx(
        2 * frequency)

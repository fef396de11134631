"""Free torsional vibration of two inertias (MODEL.md check value 1303.36 Hz, thesis 5.4.10)."""

import numpy as np
from numpy.testing import assert_allclose

from engines.mbs import chung_hulbert, simulate

from .mbs_models import two_inertias

J1, J2, C = 1.006, 0.006, 400000.0
F_EXACT = np.sqrt(C * (1 / J1 + 1 / J2)) / (2 * np.pi)


def period_error_theory(omega_h, rho_inf):
    """Relative period elongation of generalized-alpha from its amplification matrix.

    One step of ``x'' = -w^2 x`` maps (x, v, a) linearly: L s_{n+1} = R s_n with the update
    formulas of the scheme (module ``generalized_alpha``), here written out independently.
    The principal eigenvalues are rho exp(+-i w_bar h); the period error is w / w_bar - 1.
    """
    am, af, beta, gamma = chung_hulbert(rho_inf)
    w2 = 1.0  # unit frequency, h = omega_h
    h = omega_h
    L = np.array([[1.0, 0.0, -h * h * beta], [0.0, 1.0, -h * gamma], [(1 - af) * w2, 0.0, 1 - am]])
    R = np.array([[1.0, h, h * h * (0.5 - beta)], [0.0, 1.0, h * (1 - gamma)], [-af * w2, 0.0, -am]])
    eig = np.linalg.eigvals(np.linalg.solve(L, R))
    principal = eig[np.argmax(np.abs(eig.imag))]
    return h / abs(np.angle(principal)) - 1.0


def upward_crossings(t, x):
    k = np.nonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    return t[k] - x[k] * (t[k + 1] - t[k]) / (x[k + 1] - x[k])


def test_exact_frequency():
    assert_allclose(F_EXACT, 1303.364, rtol=1e-6)


def test_period_error_matches_generalized_alpha_theory():
    """20 steps per period, rho_inf = 0.9: theory ~0.8 %. The relative motion of the rotors is a
    sampled damped sinusoid; crossings by linear interpolation are accurate to a few 1e-5 of a
    period, averaged over 30 periods, so the simulated elongation must match theory to 2 %."""
    steps_per_period = 20
    rho_inf = 0.9
    period = 1.0 / F_EXACT
    system = two_inertias(J1, J2, C)
    res = simulate(system, 30 * period, period / steps_per_period, rho_inf=rho_inf, path="numpy")
    assert res.status == "success", res.message
    twist = res.coordinate("rotor2") - res.coordinate("rotor1")
    crossings = upward_crossings(res.t, twist)
    measured = np.mean(np.diff(crossings))
    error_sim = measured / period - 1.0
    error_theory = period_error_theory(2 * np.pi / steps_per_period, rho_inf)
    assert 0.007 < error_theory < 0.009  # "about 0.8 %" (issue), and thesis 5.4.10's trend
    assert_allclose(error_sim, error_theory, rtol=0.02)
    # The simulated frequency corrected by the theoretical elongation is the exact one.
    assert_allclose((1.0 / measured) * (1.0 + error_theory), 1303.364, rtol=2e-4)


def test_period_error_at_thesis_discretisations():
    """Thesis 5.4.10 quotes ~5 % at h / T = 0.1 (and ~2 % at 400 steps/rev): theory agrees."""
    assert 0.03 < period_error_theory(2 * np.pi * 0.1, 0.9) < 0.05

"""The free-vibration period as the thesis measured it (5.4.3, Figures 39-40, Numerical Result 18).

Estimator: :func:`engines.studies.free_vibration.ringing_period` (band-pass around the natural frequency, zero
crossings on the trigonometric interpolant, after each firing); stated resolution RESOLUTION_DEG = 0.05 deg."""

import math

import numpy as np
import pytest
import scipy.linalg

from engines.description.cranktrain import from_dict, to_dict
from engines.models import run_model
from engines.studies.free_vibration import RESOLUTION_DEG, crank_ringing_period, period_comparison, ringing_period
from engines.studies.thesis import case_spec, period_cell

RPM = 4000.0


def period_deg(frequency_hz: float) -> float:
    return 360.0 * (RPM / 60.0) / frequency_hz


@pytest.mark.parametrize("steps_per_rev", [400, 800])
@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.05])
@pytest.mark.parametrize("phase", [0.0, 1.0])
def test_estimator_recovers_the_period_of_damped_sinusoid_bursts(steps_per_rev, zeta, phase):
    """Bursts e^(-zeta w t) sin(w t + phase) at 1303 Hz, one per revolution of a four-stroke cycle sampled at 4000 rpm,
    on top of order-2 and order-4.5 content (the rigid-body fluctuation a real series carries); the guess given to
    the band-pass is 5 % off. Zero crossings of a damped sinusoid are spaced by exactly its half-period."""
    step = 360.0 / steps_per_rev
    deg = np.arange(2 * steps_per_rev) * step
    period = period_deg(1303.0)
    w = 2.0 * np.pi / period
    x = 3.0 * np.sin(2.0 * np.radians(deg)) + 1.5 * np.cos(4.5 * np.radians(deg))
    for start in (100.0, 460.0):
        t = (deg - start) % 720.0
        x += np.exp(-zeta * w * t) * np.sin(w * t + phase) * (t < 300.0)
    measured = ringing_period(deg, x, 1.05 * period, [(110.0, 400.0), (470.0, 760.0)])
    assert measured.crossings >= 20
    assert measured.period_deg == pytest.approx(period, abs=RESOLUTION_DEG)
    assert all(p == pytest.approx(period, abs=RESOLUTION_DEG) for p in measured.window_periods_deg)


def linear_chain():
    """thesis-2cyl-gas without the piston mass: a linear two-inertia chain (constant inertias), gas-excited."""
    data = to_dict(case_spec(2, RPM, 1.0))
    data["masses"]["piston_kg"] = 0.0
    return from_dict(data)


@pytest.mark.slow  # 4 s on the numpy path of the MBS
def test_linear_two_inertia_chain_mbs_and_frequency_model_ring_at_the_eigenvalue():
    """The same chain in the MBS engine (auto step) and in the frequency model: both measured periods agree with
    360 (rpm / 60) / f of the damped eigenvalue of M, K, C built from the description (scipy.linalg.eigh for the
    undamped one; the damping ratio from the modal damping). We get 18.414 deg undamped (1303.36 Hz, the thesis'
    eigenvalue), 18.418 deg damped; MBS 18.461 deg (+0.23 %: generalized-alpha's period error at the auto step,
    713 steps/rev, is 0.25 % in closed form), frequency model 18.400 deg (-0.1 %), both within the estimator's
    resolution of the eigenvalue route (the MBS's once its integrator error is accounted for)."""
    spec = linear_chain()
    j = spec.masses.crank_inertia_kgm2
    mass = np.diag([j + spec.flywheel.inertia_kgm2, j])  # crank 1 carries the flywheel
    k = spec.crankshaft.stiffness_nm_per_rad[0]
    c = spec.crankshaft.relative_damping_nms_per_rad[0]
    stiffness = np.array([[k, -k], [-k, k]])
    w2, modes = scipy.linalg.eigh(stiffness, mass)
    omega, mode = math.sqrt(w2[-1]), modes[:, -1]
    zeta = mode @ (c / k * stiffness) @ mode / (2.0 * omega)  # modal damping (mass-normalised mode)
    f_damped = omega * math.sqrt(1.0 - zeta**2) / (2.0 * math.pi)
    expected = period_deg(f_damped)
    assert period_deg(omega / (2.0 * math.pi)) == pytest.approx(18.41, abs=0.005)  # thesis Figure 40, undamped

    mbs = run_model("mbs", spec, {"settle_cycles": 2, "error_estimate": False})
    assert mbs.ok, mbs.message
    steps = mbs.scalars["steps_per_rev"]
    frequency = run_model("frequency", spec, {"step_deg": 360.0 / steps})
    assert frequency.scalars["natural_frequencies_hz"][0] == pytest.approx(omega / (2.0 * math.pi), rel=1e-9)
    mbs_period = crank_ringing_period(mbs, spec, expected).period_deg
    frequency_period = crank_ringing_period(frequency, spec, expected).period_deg
    integrator = mbs.scalars["highest_mode_period_error"]  # closed form at the step used
    assert frequency_period == pytest.approx(expected, abs=RESOLUTION_DEG)
    assert mbs_period == pytest.approx(expected * (1.0 + integrator), abs=RESOLUTION_DEG)
    assert mbs_period - frequency_period == pytest.approx(expected * integrator, abs=2 * RESOLUTION_DEG)


def test_thesis_2cyl_gas_mbs_rings_slower_than_the_frequency_model():
    """thesis-2cyl-gas, big flywheel, 4000 rpm, the study's MBS settings (400 steps/rev): the thesis' sign, the MBS
    period longer than the frequency model's (NR 18: 20.0 against 18.6 deg, difference 1.4 deg, 7 %). With our gas
    curve (not the thesis' measured one) we get MBS 19.26 deg, frequency model with the crank inertia (the thesis'
    kinetostatic) 18.40 deg, difference 0.86 deg, 4.5 %; Frahme's inertia moves the frequency model to 19.17 deg
    (letter E); the MBS's local period runs from 18.4 deg (piston at a dead centre) to 20.3 deg (mid-stroke, the
    largest inertia), which brackets the thesis' 20.0; at 1600 steps/rev the MBS gives 19.09 deg (the integrator's
    0.8 % at 400 steps/rev is 0.15 deg, below the D share)."""
    spec = case_spec(2, RPM, 1.0)
    row = period_comparison(spec, {"steps_per_rev": 400, "settle_cycles": 2, "error_estimate": False})
    assert row["free_period_status"] == "succeeded"
    assert row["free_period_eigen_crank_only_deg"] == pytest.approx(18.41, abs=0.005)  # thesis: 1303.36 Hz
    mbs, ref, frahme = row["free_period_mbs_deg"], row["free_period_ref_deg"], row["free_period_frahme_deg"]
    assert mbs > ref  # the thesis' sign
    assert ref == pytest.approx(row["free_period_eigen_crank_only_deg"], abs=0.1)
    assert frahme == pytest.approx(row["free_period_eigen_frahme_deg"], abs=0.1)
    assert row["free_period_mbs_local_min_deg"] < 20.0 < row["free_period_mbs_local_max_deg"]
    cell = period_cell({**row, "natural_frequency_frahme_hz": 0.0})
    assert cell["mbs_value"] == mbs and cell["kinetostatic_value"] == ref and cell["mbs_amplitude"] == mbs
    assert cell["difference"] == pytest.approx(mbs - ref)
    assert cell["relative_difference"] == pytest.approx(abs(mbs - ref) / mbs)
    assert 0.02 < cell["relative_difference"] < 0.1 and "E" in cell["letters"]

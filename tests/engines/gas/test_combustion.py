"""Single-zone model of the shipped gas curves: closed-form limits, energy balance, smoothness, speed laws."""

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.gas.combustion import CombustionParams, cycle_pressure, operating_point
from engines.gas.generate import SPEEDS_RPM, calibrate, table_moment_nm
from engines.gas.pressure import fit_table
from engines.kinetostatic.kinematics import slider_crank
from engines.presets import THESIS_GEOMETRY as GEO
from engines.presets import THESIS_MEAN_GAS_MOMENT_NM

PARAMS = CombustionParams()


def volume(angle_deg, eps=PARAMS.compression_ratio):
    area = GEO.piston_area_m2
    u = slider_crank(np.radians(angle_deg), GEO.crank_radius_m, GEO.rod_length_m).u
    return area * GEO.stroke_m / (eps - 1.0) + area * u


def test_grid_and_determinism():
    a, p = cycle_pressure(GEO, 4000.0)
    assert_allclose(a, np.arange(0.0, 720.0, 2.0), rtol=0)
    a2, p2 = cycle_pressure(GEO, 4000.0)
    assert np.array_equal(p, p2)  # Pure and deterministic: bit for bit.


def test_motored_cycle_is_the_polytropic_closed_form():
    motored = replace(PARAMS, fuel_energy_j=0.0, kappa_burned=PARAMS.kappa_unburned)
    a, p = cycle_pressure(GEO, 3000.0, motored)
    op = operating_point(3000.0, motored)
    closed = (a >= 180.0) & (a <= 360.0 + motored.evo_atdc_deg)
    expected = op.intake_pressure_pa * (volume(180.0) / volume(a[closed])) ** motored.kappa_unburned
    # p V^kappa = const; the ODE runs at rtol 1e-10, so 1e-8 leaves margin.
    assert_allclose(p[closed], expected, rtol=1e-8)
    assert_allclose(p[360 // 2], op.intake_pressure_pa * motored.compression_ratio**motored.kappa_unburned, rtol=1e-8)


def test_energy_balance_of_the_closed_cycle():
    kappa = 1.3
    params = replace(PARAMS, kappa_unburned=kappa, kappa_burned=kappa)
    a, p = cycle_pressure(GEO, 4000.0, params)
    op = operating_point(4000.0, params)
    i0, i1 = 90, 240  # 180 and 480 deg: after the burn (x_b > 0.999999), before exhaust-valve opening.
    v = volume(a[i0:i1 + 1])
    work = np.trapezoid(p[i0:i1 + 1], v)
    internal = (p[i1] * v[-1] - p[i0] * v[0]) / (kappa - 1.0)
    # dU + p dV = dQ; the trapezoidal work on the 2-degree grid is good to ~1e-3 of Q.
    assert_allclose(internal + work, op.heat_release_j, rtol=2e-3)


def test_wiebe_phasing_and_speed_laws():
    ops = [operating_point(float(n)) for n in SPEEDS_RPM]
    burn = [op.burn_duration_deg for op in ops]
    assert np.all(np.diff(burn) > 0) and burn[-1] / burn[0] < 1.7  # Grows mildly with speed.
    for op in ops:
        half = op.soc_deg + op.burn_duration_deg * (np.log(2.0) / PARAMS.wiebe_a) ** (1 / (PARAMS.wiebe_m + 1))
        assert_allclose(half, 360.0 + PARAMS.ca50_atdc_deg, rtol=1e-12)
        assert 0.8 < op.vol_eff <= 1.0 and op.exhaust_pressure_pa > 1e5 and op.heat_release_j > 0
    assert_allclose(operating_point(PARAMS.vol_eff_peak_rpm).vol_eff, 1.0, rtol=1e-15)


def test_gas_exchange_levels():
    for speed in (750.0, 4000.0, 7000.0):
        a, p = cycle_pressure(GEO, speed)
        op = operating_point(speed)
        intake = (a >= PARAMS.overlap_deg) & (a <= 180.0)
        exhaust = (a >= 360.0 + PARAMS.evo_atdc_deg + op.blowdown_deg) & (a <= 720.0 - PARAMS.overlap_deg)
        assert_allclose(p[intake], op.intake_pressure_pa, rtol=1e-12)
        assert_allclose(p[exhaust], op.exhaust_pressure_pa, rtol=1e-12)
        evo = int((360.0 + PARAMS.evo_atdc_deg) // 2)
        assert 2.5e5 < p[evo] < 8e5  # Blowdown starts from a few bar.


@pytest.mark.parametrize("speed", SPEEDS_RPM)
def test_fifty_harmonics_fit_without_visible_ringing(speed):
    a, p = cycle_pressure(GEO, float(speed))
    ripple = fit_table(a, p, 720.0, 50).pressure_pa(a) - p
    gas_exchange = (a < 200.0) | (a > 560.0)
    # Smooth blends only: the ripple stays below 0.3 % of 1 bar in the gas exchange, 0.1 % of the peak overall.
    assert np.abs(ripple[gas_exchange]).max() < 300.0
    assert np.abs(ripple).max() < 1e-3 * p.max()


@pytest.mark.parametrize("speed", SPEEDS_RPM)
def test_every_speed_gives_positive_work_and_a_plausible_peak(speed):
    a, p = cycle_pressure(GEO, float(speed))
    moment = table_moment_nm(a, p, speed)
    assert 25.0 < moment < 60.0
    assert 4.5e6 < p.max() < 8e6 and 8.0 <= a[np.argmax(p)] - 360.0 <= 20.0


def test_default_fuel_energy_is_the_calibration():
    fuel = calibrate().fuel_energy_j
    assert_allclose(PARAMS.fuel_energy_j, fuel, atol=0.01)  # The default is the calibration rounded to 0.01 J.
    a, p = cycle_pressure(GEO, 4000.0)
    assert_allclose(table_moment_nm(a, p), THESIS_MEAN_GAS_MOMENT_NM, atol=0.005)

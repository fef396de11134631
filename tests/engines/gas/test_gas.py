"""Gas pressure: Fourier fit and synthesis, speed interpolation, gas force, the shipped calibration."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.description.cranktrain import Cylinder, Gas, PressureTable
from engines.description.errors import SpecError
from engines.gas import generate as gas_tables
from engines.gas.pressure import (
    _two_stroke_window,
    cylinder_cycle_deg,
    default_tables,
    fit_table,
    gas_curve,
    gas_force_n,
    mean_gas_moment_nm,
    supported_harmonics,
)
from engines.kinetostatic.kinematics import slider_crank
from engines.presets import THESIS_MEAN_GAS_MOMENT_NM, thesis_1cyl_gas, thesis_2cyl_gas, thesis_4cyl_gas

FINE = np.arange(0.0, 720.0, 0.05)  # Fine four-stroke grid for peaks [deg].
GRID2 = np.arange(0.0, 720.0, 2.0)  # The tables' 2-degree grid [deg].


def trig_poly(angle, cycle=720.0):
    """A known trigonometric polynomial of order 7 [Pa] and its derivative [Pa/deg]."""
    w = 2 * np.pi / cycle
    p = 2e6 + 1e6 * np.cos(w * angle) - 4e5 * np.sin(3 * w * angle) + 2.5e5 * np.cos(7 * w * angle + 0.4)
    dp = w * (-1e6 * np.sin(w * angle) - 1.2e6 * np.cos(3 * w * angle) - 1.75e6 * np.sin(7 * w * angle + 0.4))
    return p, dp


def one_table_gas(angles, pressures, speed=3000.0, harmonics=50):
    table = PressureTable(speed_rpm=speed, crank_deg=tuple(angles), pressure_pa=tuple(pressures))
    return Gas(kind="table", harmonics=harmonics, tables=(table,))


# --- the shipped calibration --------------------------------------------------------------------

def test_calibration_one_cylinder_4000rpm():
    moment = mean_gas_moment_nm(thesis_1cyl_gas())
    # Brief: 45.50 +- 0.05; the generator hits 45.500 to root-finding accuracy (the CSV's 1e-4 Pa
    # rounding moves it by ~1e-9 Nm), so 0.005 is a safe margin.
    assert_allclose(moment, [THESIS_MEAN_GAS_MOMENT_NM], atol=0.005)


@pytest.mark.parametrize(("factory", "thesis_total"), [(thesis_2cyl_gas, 90.9989), (thesis_4cyl_gas, 181.998)])
def test_thesis_load_moments(factory, thesis_total):
    # The thesis' load moments come from its (unpublished) measured curve: 0.1 Nm is the brief's bound.
    moments = mean_gas_moment_nm(factory())
    assert_allclose(moments.sum(), thesis_total, atol=0.1)
    assert_allclose(moments, moments[0], rtol=1e-9)  # Same curve, same kinematics for every cylinder.


def test_peak_pressure_and_angle_4000rpm():
    curve = gas_curve(Gas(), "four_stroke", 4000.0)
    p = curve.pressure_pa(FINE)
    peak = int(np.argmax(p))
    assert 6e6 <= p[peak] <= 8e6
    assert 10.0 <= FINE[peak] - 360.0 <= 20.0


def test_every_shipped_speed_does_positive_work_with_a_plausible_peak():
    spec = thesis_1cyl_gas()
    speeds = [t.speed_rpm for t in default_tables()]
    assert {750.0, 2000.0, 4000.0, 6000.0} <= set(speeds)
    for speed in speeds:
        moment = mean_gas_moment_nm(spec, speed)[0]
        assert 25.0 < moment < 60.0, (speed, moment)
        p = gas_curve(Gas(), "four_stroke", speed).pressure_pa(FINE)
        assert 4e6 < p.max() < 9e6 and 5.0 < FINE[np.argmax(p)] - 360.0 < 25.0, speed


def test_regenerated_tables_equal_the_shipped_file():
    assert gas_tables.compare() is None  # Compares every value to 1e-6 relative.


# --- Fourier fit and synthesis ------------------------------------------------------------------

def test_fit_reproduces_a_trigonometric_polynomial_on_a_uniform_grid():
    p, _ = trig_poly(GRID2)
    curve = fit_table(GRID2, p, 720.0, 50)
    # Exact up to round-off of an FFT of 360 values of size ~1e6 Pa: 1e-10 relative.
    assert_allclose(curve.pressure_pa(FINE), trig_poly(FINE)[0], rtol=1e-10)
    assert_allclose(curve.mean_pa, 2e6, rtol=1e-12)
    assert_allclose(curve.sin_pa[2], -4e5, rtol=1e-10)
    assert np.abs(curve.cos_pa[8:]).max() < 1e-4  # Orders the polynomial lacks: round-off only [Pa].


def test_fit_reproduces_a_trigonometric_polynomial_on_a_non_uniform_grid():
    rng = np.random.default_rng(7)
    angles = np.sort(rng.uniform(0.0, 720.0, 400))
    angles = angles[np.diff(angles, append=angles[0] + 720.0) > 0.05]
    assert supported_harmonics(angles, 720.0) >= 7
    curve = fit_table(angles, trig_poly(angles)[0], 720.0, 7)
    # A well-conditioned least-squares solve of an exactly representable function: round-off only.
    assert_allclose(curve.pressure_pa(FINE), trig_poly(FINE)[0], rtol=1e-10)


def test_uniform_grid_fit_is_the_least_squares_fit():
    p = gas_tables.read()[1][:, 5]  # The shipped 4000 rpm column.
    dft = fit_table(GRID2, p, 720.0, 50)
    shifted = fit_table(GRID2 + 1e-6, p, 720.0, 50)  # Off the uniform path: least squares.
    x = np.arange(0.0, 720.0, 0.5)
    # The 1e-6 deg shift moves the curve by at most 1e-6 deg * |dp/dangle| ~ 1 Pa out of 6e6.
    assert_allclose(shifted.pressure_pa(x + 1e-6), dft.pressure_pa(x), atol=2.0)


def test_harmonics_are_capped_by_the_table():
    assert supported_harmonics(GRID2, 720.0) == 179
    coarse = np.arange(0.0, 720.0, 20.0)  # 36 points, 20-degree steps: 720 / 40 = 18.
    assert supported_harmonics(coarse, 720.0) == 17
    curve = fit_table(coarse, trig_poly(coarse)[0], 720.0, 50)
    assert curve.harmonics == 17


def test_derivative_matches_finite_differences():
    curve = gas_curve(Gas(), "four_stroke", 4000.0)
    x = np.linspace(-30.0, 750.0, 997)  # Non-uniform relative to the cycle: direct path; outside [0, 720).
    h = 1e-4  # Central differences: truncation ~ h^2 p''' ~ 1e-2 Pa/deg, round-off ~ 1e-16 * 7e6 / h ~ 1e-5.
    fd = (curve.pressure_pa(x + h) - curve.pressure_pa(x - h)) / (2 * h)
    assert_allclose(curve.dpressure_pa_per_deg(x), fd, atol=0.1)
    _, dp = trig_poly(FINE)
    poly = fit_table(GRID2, trig_poly(GRID2)[0], 720.0, 50)
    assert_allclose(poly.dpressure_pa_per_deg(FINE), dp, rtol=1e-9, atol=1e-4)


def test_fft_path_equals_direct_sum():
    curve = gas_curve(Gas(), "four_stroke", 4000.0)
    rows = (np.arange(0.0, 1440.0, 0.5)[None, :] + np.array([[0.0], [180.3], [-90.0]])) % 720.0
    w = 2 * np.pi / 720
    direct = curve.mean_pa + sum(curve.cos_pa[k - 1] * np.cos(k * w * rows) + curve.sin_pa[k - 1] * np.sin(k * w * rows)
                                 for k in range(1, curve.harmonics + 1))
    # Both sum the same 50 terms; an FFT of size 1440 adds round-off ~1e-15 * 1e7 Pa.
    assert_allclose(curve.pressure_pa(rows), direct, atol=1e-6)
    assert_allclose(curve.pressure_pa(rows[0, :5]), direct[0, :5], atol=1e-6)


# --- sources, speeds, cylinders -----------------------------------------------------------------

def test_interpolation_across_speed_averages_coefficients():
    tables = default_tables()
    lo, hi = tables[1], tables[2]  # 1000 and 2000 rpm
    a, b = gas_curve(Gas(), "four_stroke", lo.speed_rpm), gas_curve(Gas(), "four_stroke", hi.speed_rpm)
    mid = gas_curve(Gas(), "four_stroke", 0.5 * (lo.speed_rpm + hi.speed_rpm))
    assert_allclose(mid.mean_pa, 0.5 * (a.mean_pa + b.mean_pa), rtol=1e-14)
    assert_allclose(mid.cos_pa, 0.5 * (a.cos_pa + b.cos_pa), rtol=1e-12, atol=1e-9)
    assert_allclose(mid.sin_pa, 0.5 * (a.sin_pa + b.sin_pa), rtol=1e-12, atol=1e-9)


def test_outside_the_speed_range_the_nearest_table_and_one_table_everywhere():
    lowest = gas_curve(Gas(), "four_stroke", 750.0)
    assert_allclose(gas_curve(Gas(), "four_stroke", 300.0).cos_pa, lowest.cos_pa, rtol=0)
    highest = gas_curve(Gas(), "four_stroke", default_tables()[-1].speed_rpm)
    assert_allclose(gas_curve(Gas(), "four_stroke", 12000.0).sin_pa, highest.sin_pa, rtol=0)
    p, _ = trig_poly(GRID2)
    gas = one_table_gas(GRID2, p)
    for speed in (100.0, 3000.0, 9000.0):
        assert_allclose(gas_curve(gas, "four_stroke", speed).pressure_pa(FINE), trig_poly(FINE)[0], rtol=1e-10)


def test_cylinder_phase_follows_the_firing_angle():
    spec = thesis_2cyl_gas()  # Firing 360 and 540 deg.
    shaft = np.arange(0.0, 720.0, 0.25)
    assert_allclose(cylinder_cycle_deg(spec, [540.0, 0.0]), [[540.0, 0.0], [360.0, 540.0]])
    force = gas_force_n(spec, shaft)
    peaks = shaft[np.argmax(force, axis=1)]
    assert_allclose(peaks[1] - peaks[0], 180.0, atol=1e-9)
    assert 370.0 <= peaks[0] <= 380.0


def test_gas_force_on_arbitrary_angles_equals_the_grid():
    spec = thesis_4cyl_gas()
    shaft = np.arange(-360.0, 1080.0, 0.5)
    grid = gas_force_n(spec, shaft)
    some = gas_force_n(spec, shaft[[7, 700, 1500, 2000]])  # Not a grid: direct sum.
    assert_allclose(some, grid[:, [7, 700, 1500, 2000]], rtol=1e-10, atol=1e-6)
    assert_allclose(grid[:, :1440], grid[:, 1440:], atol=1e-6)  # Periodic in 720 deg.
    area = spec.geometry.piston_area_m2
    peak = (gas_curve(spec.gas, "four_stroke", 4000.0).pressure_pa(FINE).max() - 1e5) * area
    assert_allclose(grid.max(), peak, rtol=1e-3)  # 0.5-degree grid against a 0.05-degree one, near the peak.


def test_cached_curves_are_read_only():
    curve = gas_curve(Gas(), "four_stroke", 4000.0)
    with pytest.raises(ValueError, match="read-only"):
        curve.cos_pa[0] = 0.0


def test_kind_none_gives_zero_force_and_moment():
    spec = thesis_2cyl_gas().with_changes(gas=Gas(kind="none"))
    assert_allclose(gas_force_n(spec, np.arange(0.0, 720.0, 1.0)), 0.0, atol=0)
    assert_allclose(mean_gas_moment_nm(spec), [0.0, 0.0], atol=0)
    assert_allclose(gas_curve(spec.gas, "four_stroke", 4000.0).pressure_pa([0.0, 360.0]), 1e5)


def test_two_stroke_uses_the_firing_window_and_repeats_every_360_deg():
    spec = thesis_1cyl_gas().with_changes(cycle="two_stroke", cylinders=(Cylinder(tdc_deg=0.0, firing_deg=0.0),))
    curve = gas_curve(spec.gas, "two_stroke", 4000.0)
    assert curve.cycle_deg == 360.0
    x = np.arange(-150.0, 150.0, 2.0)  # Away from the scavenging blend at BDC.
    four = gas_curve(Gas(), "four_stroke", 4000.0)
    # Same 2-degree samples, refitted over 360 deg: they agree to the two fits' ripple (~1e-4 of the peak).
    assert_allclose(curve.pressure_pa(x), four.pressure_pa(360.0 + x), atol=2e3)
    window = _two_stroke_window(default_tables()[4])
    ripple = curve.pressure_pa(window.crank_deg) - window.pressure_pa
    # The scavenging blend keeps the fit free of ringing: ~1e-4 of 1 bar in the gas exchange near BDC.
    far = (np.array(window.crank_deg) > 90.0) & (np.array(window.crank_deg) < 270.0)
    assert np.abs(ripple).max() < 500.0 and np.abs(ripple[far]).max() < 100.0
    shaft = np.arange(0.0, 720.0, 0.5)
    force = gas_force_n(spec, shaft)
    assert_allclose(force[:, :720], force[:, 720:], atol=1e-6)
    assert 10.0 <= shaft[np.argmax(force[0, :720])] <= 20.0
    two_stroke_moment = mean_gas_moment_nm(spec)[0]
    # Every revolution fires: about twice the four-stroke moment, less the missing pumping loop.
    assert 1.8 * THESIS_MEAN_GAS_MOMENT_NM < two_stroke_moment < 2.3 * THESIS_MEAN_GAS_MOMENT_NM


def test_crankcase_pressure_does_no_net_work():
    spec = thesis_2cyl_gas()
    base = mean_gas_moment_nm(spec)
    for p_cc in (0.0, 3e5):
        other = spec.with_changes(gas=Gas(crankcase_pressure_pa=p_cc))
        # The crankcase term p_cc A u' integrates to zero over a cycle; spectral quadrature: round-off.
        assert_allclose(mean_gas_moment_nm(other), base, atol=1e-9)
    constant = one_table_gas(GRID2, np.full(360, 2.0e5))
    assert_allclose(mean_gas_moment_nm(spec.with_changes(gas=constant)), 0.0, atol=1e-9)


def test_mean_moment_matches_an_independent_quadrature():
    spec = thesis_1cyl_gas()
    g = spec.geometry
    x = np.linspace(0.0, 720.0, 20001)  # Simpson-free check: trapezoid on a much finer grid.
    p = gas_curve(spec.gas, "four_stroke", 4000.0).pressure_pa(x)
    du = slider_crank(np.radians(x), g.crank_radius_m, g.rod_length_m).du
    work = np.trapezoid((p - 1e5) * g.piston_area_m2 * du, np.radians(x))
    assert_allclose(mean_gas_moment_nm(spec)[0], work / (4 * np.pi), rtol=1e-9)


# --- table errors ---------------------------------------------------------------------------------

def test_table_for_the_wrong_cycle_is_rejected_with_its_field():
    p, _ = trig_poly(GRID2)
    gas = one_table_gas(GRID2, p)
    with pytest.raises(SpecError) as err:
        gas_curve(gas, "two_stroke", 3000.0)
    assert err.value.field == "tables[0].crank_deg[359]"
    half = np.arange(0.0, 360.0, 2.0)
    with pytest.raises(SpecError) as err:
        gas_curve(one_table_gas(half, trig_poly(half)[0]), "four_stroke", 3000.0)
    assert err.value.field == "tables[0].crank_deg" and "gap" in err.value.message


def test_table_whose_fit_goes_negative_is_rejected():
    step = np.where((GRID2 > 340) & (GRID2 < 380), 8e6, 1.0)  # A 1 Pa floor with a square pulse.
    with pytest.raises(SpecError) as err:
        gas_curve(one_table_gas(GRID2, step), "four_stroke", 3000.0)
    assert err.value.field == "tables[0].pressure_pa"


def test_uneven_sampling_within_the_rule_still_fits():
    # Dense sampling on a quarter of the cycle, 20-degree steps elsewhere.
    angles = np.concatenate([np.arange(0.0, 180.0, 0.01), np.arange(180.0, 720.0, 20.0)])
    assert supported_harmonics(angles, 720.0) == 18
    p, _ = trig_poly(angles)
    curve = fit_table(angles, p, 720.0, 18)  # Still well posed: the rule keeps it stable.
    assert_allclose(curve.pressure_pa(FINE), trig_poly(FINE)[0], rtol=1e-8)

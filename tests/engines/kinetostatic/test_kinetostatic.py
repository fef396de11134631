"""The kinetostatic model against the thesis' check values and hand-derived closed forms."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.description.cranktrain import Cylinder, Gas, Masses
from engines.description.errors import SpecError
from engines.kinetostatic.model import KinetostaticOptions, run_kinetostatic
from engines.presets import firing_order_cylinders, preset

M, R, L = 0.5, 0.045, 0.150  # Thesis Table 4: piston mass, crank throw, rod length.
LAM = R / L


def omega(rpm):
    return rpm * np.pi / 30.0


def accel_over_r_omega2(theta):
    """u''(theta) / r for the centric crank (thesis eq. 3)."""
    s, c = np.sin(theta), np.cos(theta)
    return c + LAM * (1 - 2 * s**2 + LAM**2 * s**4) / (1 - LAM**2 * s**2) ** 1.5


@pytest.mark.parametrize(("rpm", "thesis_max_n"), [(750, 180.43), (4000, 5132.19)])
def test_one_cylinder_free_force_maximum(rpm, thesis_max_n):
    result = run_kinetostatic(preset("thesis-1cyl-nogas").with_changes(speed_rpm=rpm))
    peak = result.scalars["free_force_vertical_max_n"]
    # The maximum sits at TDC (0 deg is on the grid): m r w^2 (1 + lam), exact up to round-off.
    assert_allclose(peak, M * R * omega(rpm) ** 2 * (1 + LAM), rtol=1e-12)
    # The thesis prints two decimals.
    assert round(peak, 2) == thesis_max_n


def test_two_cylinder_free_force_maximum():
    result = run_kinetostatic(preset("thesis-2cyl-nogas"))
    assert round(result.scalars["free_force_vertical_max_n"], 2) == 2368.71
    # First orders of cranks at 0 and 180 deg cancel.
    assert result.scalars["free_force_vertical_order1_n"] < 1e-9 * result.scalars["free_force_vertical_max_n"]


@pytest.mark.parametrize("name", ["thesis-1cyl-nogas", "thesis-2cyl-gas", "thesis-4cyl-gas"])
def test_mean_mass_moment_is_zero(name):
    result = run_kinetostatic(preset(name))
    mass_moment = np.array([c["mass_moment_nm"] for c in result.cylinders])
    # Exact zero over a full period; round-off relative to the amplitude.
    assert abs(mass_moment.sum(axis=0).mean()) < 1e-12 * np.abs(mass_moment).max()
    assert_allclose(result.scalars["torque_mean_nm"], result.scalars["gas_torque_mean_nm"], atol=1e-9)


def test_gas_force_does_not_enter_the_free_force():
    with_gas = run_kinetostatic(preset("thesis-2cyl-gas"))
    without = run_kinetostatic(preset("thesis-2cyl-gas").with_changes(gas=Gas(kind="none")))
    assert_allclose(with_gas.series["free_force_vertical_n"], without.series["free_force_vertical_n"], atol=1e-9)
    gas_moments = sum(c["gas_moment_nm"] for c in with_gas.cylinders)
    assert np.abs(gas_moments).max() > 100.0
    assert_allclose(with_gas.series["torque_nm"] - without.series["torque_nm"], gas_moments, atol=1e-9)


def test_inline_four_orders_against_series_expansion():
    """Inline four: first order cancels; 2nd-order amplitude 4 m r w^2 A2 with the classical expansion
    u''/r = cos t + A2 cos 2t - A4 cos 4t + A6 cos 6t - ..., A2 = lam + lam^3/4 + 15 lam^5/128."""
    spec = preset("thesis-4cyl-gas").with_changes(gas=Gas(kind="none"))
    s = run_kinetostatic(spec).scalars
    f = M * R * omega(4000) ** 2
    a2 = LAM + LAM**3 / 4 + 15 * LAM**5 / 128
    a4 = LAM**3 / 4 + 3 * LAM**5 / 16 + 35 * LAM**7 / 256
    assert s["free_force_vertical_order1_n"] < 1e-9 * f
    # Leading order 4 m r w^2 lam: the next term of the series is lam^2/4 = 2.3 % of it.
    assert_allclose(s["free_force_vertical_order2_n"], 4 * f * LAM, rtol=0.03)
    # Truncation after lam^5 leaves O(lam^7) ~ 2e-4 relative.
    assert_allclose(s["free_force_vertical_order2_n"], 4 * f * a2, rtol=3e-4)
    # A4 truncated after lam^7 leaves O(lam^9) ~ 2e-5 against 7e-3, i.e. 3e-4 relative.
    assert_allclose(s["free_force_vertical_order4_n"], 4 * f * a4, rtol=1e-3)


def test_v_twin_first_order_force_rotates_with_constant_magnitude():
    """90-degree V-twin on a common pin (banks -45/+45 deg): the two first-order forces add up to a
    vector of constant length m r w^2 rotating with the crank (hand derivation in the docstring of
    crank_forces: F_k = m u''_k w^2 along the axis of cylinder k)."""
    base = preset("thesis-2cyl-nogas")
    spec = base.with_changes(cylinders=(Cylinder(tdc_deg=0, firing_deg=360, bank_deg=-45),
                                        Cylinder(tdc_deg=90, firing_deg=450, bank_deg=45)))
    result = run_kinetostatic(spec)
    phi = np.deg2rad(result.series["shaft_deg"])
    f = M * R * omega(4000) ** 2
    t1, t2 = phi, phi - np.pi / 2
    axis1, axis2 = np.array([-1, 1]) / np.sqrt(2), np.array([1, 1]) / np.sqrt(2)
    expected = f * (np.outer(accel_over_r_omega2(t1), axis1) + np.outer(accel_over_r_omega2(t2), axis2))
    assert_allclose(result.series["free_force_horizontal_n"], expected[:, 0], atol=1e-9 * f)
    assert_allclose(result.series["free_force_vertical_n"], expected[:, 1], atol=1e-9 * f)
    # First order: vertical f/sqrt2 (cos phi + sin phi), horizontal f/sqrt2 (sin phi - cos phi): amplitude f each,
    # together a vector of length f.
    assert_allclose(result.scalars["free_force_vertical_order1_n"], f, rtol=1e-9)
    assert_allclose(result.scalars["free_force_horizontal_order1_n"], f, rtol=1e-9)


def test_boxer_forces_cancel_and_leave_a_yawing_moment():
    """Boxer twin: horizontal cylinders (banks +90/-90 deg), pins 180 deg apart, so both pistons have
    the same crank angle and opposite axes: all forces cancel; the yawing moment is m u'' w^2 (z1 - z2)."""
    z2 = 0.1
    spec = preset("thesis-2cyl-nogas").with_changes(
        cylinders=(Cylinder(tdc_deg=0, firing_deg=360, bank_deg=90),
                   Cylinder(tdc_deg=0, firing_deg=0, bank_deg=-90, axial_position_m=z2)))
    result = run_kinetostatic(spec)
    f = M * R * omega(4000) ** 2
    phi = np.deg2rad(result.series["shaft_deg"])
    assert np.abs(result.series["free_force_horizontal_n"]).max() < 1e-9 * f
    assert np.abs(result.series["free_force_vertical_n"]).max() < 1e-9 * f
    assert_allclose(result.series["free_moment_vertical_nm"], -f * accel_over_r_omega2(phi) * z2, atol=1e-9 * f)


def test_rotating_masses_and_rod_two_mass_split():
    """Rod mass split into big-end (rotating) and small-end (oscillating) parts; a rotating mass at
    the pin gives m r w^2 of first order in both directions."""
    base = preset("thesis-1cyl-nogas")
    spec = base.with_changes(masses=Masses(piston_kg=0.0, crank_inertia_kgm2=0.006, crank_rotating_kg=0.2,
                                           rod_kg=0.6, rod_cg_from_big_end_m=0.05))
    assert_allclose(spec.rotating_mass_kg, 0.2 + 0.6 * (1 - 0.05 / 0.15), rtol=1e-15)
    assert_allclose(spec.oscillating_mass_kg, 0.6 * 0.05 / 0.15, rtol=1e-15)
    only_rotating = base.with_changes(masses=Masses(piston_kg=0.0, crank_inertia_kgm2=0.006, crank_rotating_kg=0.6))
    s = run_kinetostatic(only_rotating).scalars
    f = 0.6 * R * omega(4000) ** 2
    assert_allclose(s["free_force_vertical_order1_n"], f, rtol=1e-12)
    assert_allclose(s["free_force_horizontal_order1_n"], f, rtol=1e-12)
    assert s["free_force_vertical_order2_n"] < 1e-9 * f


def test_pin_offset_tangential_force_matches_rod_geometry():
    """With a desaxe pin the tangential force from virtual work (F_P u'/r) equals the rod force's
    component along the crank's direction of motion, computed from the positions."""
    g = preset("thesis-2cyl-gas").geometry
    from dataclasses import replace

    spec = preset("thesis-1cyl-gas").with_changes(geometry=replace(g, pin_offset_m=0.01))
    cyl = run_kinetostatic(spec).cylinders[0]
    theta = np.deg2rad(run_kinetostatic(spec).series["shaft_deg"])
    lateral = R * np.sin(theta) - 0.01
    axial = np.sqrt(L**2 - lateral**2)
    along_motion = (lateral * np.cos(theta) + axial * np.sin(theta)) / L
    assert_allclose(cyl["tangential_force_n"], cyl["rod_force_n"] * along_motion,
                    atol=1e-9 * np.abs(cyl["rod_force_n"]).max())


def test_two_stroke_cycle_is_one_revolution():
    spec = preset("thesis-1cyl-nogas").with_changes(cycle="two_stroke",
                                                     cylinders=(Cylinder(tdc_deg=0, firing_deg=0),))
    result = run_kinetostatic(spec, KinetostaticOptions(step_deg=1.0))
    assert result.series["shaft_deg"][-1] == 359.0
    assert_allclose(result.scalars["free_force_vertical_max_n"], M * R * omega(4000) ** 2 * (1 + LAM), rtol=1e-12)


def test_step_must_divide_the_cycle():
    with pytest.raises(SpecError, match="options.step_deg"):
        run_kinetostatic(preset("thesis-1cyl-nogas"), KinetostaticOptions(step_deg=0.7))
    with pytest.raises(SpecError, match="step_deg"):
        KinetostaticOptions(step_deg=-1)


def test_firing_order_helper_builds_the_thesis_four():
    cylinders = firing_order_cylinders([1, 3, 4, 2], 180.0)
    assert [c.tdc_deg for c in cylinders] == [0, 180, 180, 0]
    assert [c.firing_deg for c in cylinders] == [360, 180, 540, 0]

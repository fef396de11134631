"""The cranktrain multibody model against the kinetostatic and rigid-shaft models (thesis 5.1-5.5)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.analytic import AnalyticOptions, run_analytic
from engines.cranktrain_mbs import MbsOptions, RunupOptions, run_mbs, run_mbs_runup
from engines.description import Flywheel, Load
from engines.errors import SpecError
from engines.gas import mean_gas_moment_nm
from engines.kinetostatic import KinetostaticOptions, run_kinetostatic
from engines.presets import preset

QUANTITIES = ("free_force_vertical_n", "free_force_horizontal_n", "torque_nm")


def relative_to_amplitude(a, b):
    amplitude = max(0.5 * np.ptp(b), 1.0)
    return np.abs(np.asarray(a) - np.asarray(b)).max() / amplitude


@pytest.mark.parametrize("name", ["thesis-1cyl-gas", "thesis-2cyl-gas", "thesis-4cyl-gas"])
def test_constant_speed_driver_reproduces_the_kinetostatic_model(name):
    """Thesis 5.3.3: with every crank driven at constant speed the MBS is the kinetostatic model.
    Positions are exact (constraints), reactions come from the index-1 equations: round-off only."""
    spec = preset(name)
    mbs = run_mbs(spec, MbsOptions(constant_speed=True, settle_cycles=0, steps_per_rev=200))
    assert mbs.ok, mbs.message
    kin = run_kinetostatic(spec, KinetostaticOptions(step_deg=360 / 200))
    assert_allclose(mbs.series["shaft_deg"], kin.series["shaft_deg"], atol=1e-9)
    for quantity in QUANTITIES:
        assert relative_to_amplitude(mbs.series[quantity], kin.series[quantity]) < 1e-6, quantity


def test_huge_flywheel_converges_to_the_kinetostatic_model():
    """Thesis 5.3.3: J_F = 1e6 kg m^2 leaves a speed fluctuation of ~1e-9, so the free force and torque
    match the kinetostatic model up to the time-integration error of the free motion (~1e-6)."""
    spec = preset("thesis-1cyl-gas").with_changes(flywheel=Flywheel(inertia_kgm2=1e6), load=Load(kind="mean_gas"))
    mbs = run_mbs(spec, MbsOptions(settle_cycles=0, steps_per_rev=200))
    assert mbs.ok, mbs.message
    kin = run_kinetostatic(spec, KinetostaticOptions(step_deg=360 / 200))
    assert mbs.scalars["cyclic_irregularity"] < 1e-7
    for quantity in ("free_force_vertical_n", "torque_nm"):
        assert relative_to_amplitude(mbs.series[quantity], kin.series[quantity]) < 1e-4, quantity


def test_without_flywheel_the_free_force_exceeds_the_kinetostatic_one():
    """Thesis 5.1.3: with J = 0.006 kg m^2 the speed fluctuation raises the free-force amplitude by
    about 8 % (no gas, one cylinder); with J_F = 1 kg m^2 the difference is below 1 %."""
    small = preset("thesis-1cyl-nogas").with_changes(flywheel=Flywheel(inertia_kgm2=0.0))
    big = preset("thesis-1cyl-nogas")
    ratios = []
    for spec in (small, big):
        mbs = run_mbs(spec, MbsOptions(settle_cycles=0, steps_per_rev=400))
        assert mbs.ok, mbs.message
        kin = run_kinetostatic(spec)
        ratios.append(mbs.scalars["free_force_vertical_max_n"] / kin.scalars["free_force_vertical_max_n"] - 1)
    assert 0.05 < ratios[0] < 0.12
    assert abs(ratios[1]) < 0.01


def test_rigid_shaft_limit_equals_the_analytical_dynamics():
    """Stiffness x1000 makes the shaft practically rigid (the numerical damping of generalized-alpha
    removes the unresolved 41 kHz vibration): crank speed equals the energy method's."""
    spec = preset("thesis-2cyl-gas").with_changes(flywheel=Flywheel(inertia_kgm2=0.1))
    mbs = run_mbs(spec, MbsOptions(stiffness_factor=1000.0, settle_cycles=1, steps_per_rev=400, rho_inf=0.8))
    assert mbs.ok, mbs.message
    rigid = run_analytic(spec, AnalyticOptions(step_deg=360 / 400))
    assert_allclose(mbs.series["omega_rad_s"], rigid.series["omega_rad_s"], rtol=1e-5)


def test_two_cylinder_steady_state_mean_speed_and_section_moment():
    """Thesis 4.1.2 / 5.4: started in steady state the mean speed stays at nominal and the section
    carries the mean gas moment of cylinder 2 (order 0)."""
    spec = preset("thesis-2cyl-gas")
    mbs = run_mbs(spec, MbsOptions(settle_cycles=2, cycles=1))
    assert mbs.ok, mbs.message
    assert abs(mbs.scalars["mean_speed_rpm"] - 4000.0) < 0.05
    assert abs(mbs.scalars["mean_speed_drift_rpm_per_cycle"]) < 0.01
    cylinder2 = mean_gas_moment_nm(spec)[1]
    assert_allclose(mbs.scalars["section_moment_mean_nm"][0], cylinder2, rtol=5e-3)


def test_four_cylinder_section_means_are_three_two_one_times_the_cylinder_mean():
    spec = preset("thesis-4cyl-gas")
    mbs = run_mbs(spec, MbsOptions(settle_cycles=1, cycles=1, steps_per_rev=200))
    assert mbs.ok, mbs.message
    per_cylinder = float(np.mean(mean_gas_moment_nm(spec)))
    assert_allclose(mbs.scalars["section_moment_mean_nm"], [3 * per_cylinder, 2 * per_cylinder, per_cylinder],
                    rtol=5e-3)


def test_result_contract_names():
    mbs = run_mbs(preset("thesis-2cyl-gas"), MbsOptions(settle_cycles=0, steps_per_rev=100))
    d = mbs.to_dict()
    series = d["series"]
    assert {"shaft_deg", "omega_rad_s", "free_force_vertical_n", "free_force_horizontal_n", "torque_nm",
            "section_moment_nm", "crank_speed_rad_s"} <= set(series)
    assert len(series["section_moment_nm"]) == 1 and len(series["crank_speed_rad_s"]) == 2
    assert len(series["cylinders"]) == 2 and "piston_travel_m" in series["cylinders"][0]
    assert {"mean_speed_rpm", "cyclic_irregularity", "solve_wall_s", "steps", "newton_iterations"} <= set(d["scalars"])
    assert series["shaft_deg"][0] == 0.0 and len(series["shaft_deg"]) == 200


def test_stall_below_the_critical_speed_is_a_failed_result_with_the_reason():
    spec = preset("thesis-2cyl-gas").with_changes(speed_rpm=750, flywheel=Flywheel(inertia_kgm2=0.0))
    result = run_mbs(spec)
    assert result.status == "failed"
    assert "rpm" in result.message


def test_options_are_checked():
    with pytest.raises(SpecError, match="steps_per_rev"):
        MbsOptions(steps_per_rev=3)
    with pytest.raises(SpecError, match="rho_inf"):
        MbsOptions(rho_inf=1.5)
    with pytest.raises(SpecError, match="speed_to_rpm"):
        RunupOptions(speed_from_rpm=3000, speed_to_rpm=2000)


def test_short_run_up_follows_the_ramp_and_can_be_cancelled():
    spec = preset("thesis-2cyl-gas")
    options = RunupOptions(speed_from_rpm=3000, speed_to_rpm=3400, rate_rpm_per_s=4000, steps_per_rev_at_start=200)
    result = run_mbs_runup(spec, options)
    assert result.ok, result.message
    assert abs(result.scalars["final_speed_rpm"] - 3400) < 10
    speeds = result.series["speed_rpm"]
    assert np.all(np.diff(speeds) > 0) and speeds[0] > 3000 and speeds[-1] < 3400
    assert len(result.series["section_moment_amplitude_nm"][0]) == len(speeds)
    calls = []
    cancelled = run_mbs_runup(spec, options, progress=lambda f, m: calls.append(f) or len(calls) < 2)
    assert cancelled.status == "cancelled"

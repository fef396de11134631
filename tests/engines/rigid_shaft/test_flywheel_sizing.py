"""Flywheel sizing (engines/flywheel_sizing.py): root finding on the analytical dynamics and the classical
excess-work estimate beside it."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import minimize_scalar

from engines.core.options import parse_options
from engines.description.cranktrain import Flywheel, Load
from engines.description.errors import SpecError
from engines.models import run_model
from engines.presets import preset
from engines.rigid_shaft.analytic import run_analytic
from engines.rigid_shaft.energy import shaft_grid
from engines.rigid_shaft.flywheel_sizing import FlywheelSizingOptions, excess_work_j, run_flywheel_sizing

R, L, M_OSC = 0.045, 0.150, 0.5


def du(theta):
    s = np.sin(theta)
    return R * (s + (R / L) * s * np.cos(theta) / np.sqrt(1.0 - (R / L * s) ** 2))


@pytest.mark.parametrize("target", [1 / 150, 1 / 200, 1 / 300])
def test_sized_flywheel_gives_the_target(target):
    """A fresh analytic run with the found inertia must give the target delta to 1e-6 (the sizing itself stops at
    1e-12 in J, i.e. ~1e-12 in delta)."""
    spec = preset("thesis-2cyl-gas")
    r = run_flywheel_sizing(spec, FlywheelSizingOptions(target_irregularity=target))
    assert r.ok, r.message
    inertia = r.scalars["flywheel_inertia_kgm2"]
    assert_allclose(r.scalars["cyclic_irregularity"], target, rtol=1e-9)
    check = run_analytic(spec.with_changes(flywheel=Flywheel(inertia_kgm2=inertia)))
    assert_allclose(check.scalars["cyclic_irregularity"], target, rtol=1e-6)
    assert r.spec == spec and r.series["omega_rad_s"].size == 1440


def test_more_uniform_speed_needs_more_flywheel():
    inertias = [run_flywheel_sizing(preset("thesis-2cyl-gas"), FlywheelSizingOptions(target_irregularity=t))
                .scalars["flywheel_inertia_kgm2"] for t in (1 / 150, 1 / 200, 1 / 300)]
    assert inertias[0] < inertias[1] < inertias[2]


def test_excess_work_of_the_mass_torque_has_a_closed_form():
    """Without gas the constant-speed torque is the mass moment -1/2 J_eff' w^2, whose integral is
    -1/2 w^2 (J_eff - const): the excess work is 1/2 w^2 m (max - min of sum u'^2); the minimum is 0 at the
    dead centres of the 0/180 deg two-cylinder. Tolerance 1e-9 (both sides spectral / bounded optimisation)."""
    spec = preset("thesis-2cyl-nogas")
    peak = minimize_scalar(lambda p: -(du(p) ** 2 + du(p - math.pi) ** 2), bounds=(0.3, 2.0), method="bounded",
                           options={"xatol": 1e-12})
    expected = 0.5 * spec.omega_rad_s**2 * M_OSC * (-peak.fun)
    assert_allclose(excess_work_j(spec), expected, rtol=1e-9)


@pytest.mark.parametrize("name", ["thesis-2cyl-gas", "thesis-4cyl-gas", "thesis-1cyl-gas", "thesis-1cyl-nogas"])
def test_excess_work_estimate_is_close_to_the_sizing(name):
    """At 1/200 the classical J = dW / (delta w^2) is within 3 % of the root-found flywheel (0.01 % for the
    two-cylinder, 3 % for the four-cylinder, whose flywheel is small). The brief expected 10-20 %; the physics
    gives less: the estimate is exact for a constant inertia with the speed taken constant in the mass moments,
    and what it drops is the variation of the reduced inertia m sum u'^2 (in (J_eff - J) alpha and in the
    speed-dependence of the mass torque). So its relative error stays below that variation over J, which is the
    assertion here (4 % for the four-cylinder with 0.08 kg m^2, 0.2 % for the two-cylinder with 0.8)."""
    spec = preset(name)
    r = run_flywheel_sizing(spec)
    assert r.ok, r.message
    sized, estimate = r.scalars["flywheel_inertia_kgm2"], r.scalars["excess_work_estimate_kgm2"]
    assert_allclose(r.scalars["estimate_to_sizing_ratio"], estimate / sized, rtol=1e-12)
    grid = shaft_grid(spec, 0.0, 1440)
    variation = float(grid.j_eff.max() - grid.j_eff.min()) / r.scalars["shaft_inertia_kgm2"]
    assert abs(estimate / sized - 1.0) < variation
    assert abs(estimate / sized - 1.0) < 0.05
    # the classical total inertia, from the reported excess work
    assert_allclose(r.scalars["excess_work_total_inertia_kgm2"],
                    r.scalars["excess_work_j"] / (1 / 200 * spec.omega_rad_s**2), rtol=1e-12)


def test_no_flywheel_needed_is_said():
    r = run_flywheel_sizing(preset("thesis-4cyl-gas"), FlywheelSizingOptions(target_irregularity=1 / 40))
    assert r.status == "failed" and "no flywheel needed" in r.message
    assert r.scalars["cyclic_irregularity_without_flywheel"] < 1 / 40


def test_sizing_below_the_critical_speed_without_flywheel():
    """At 750 rpm the bare two-cylinder is refused by the analytic model; the sizing still brackets from the
    working side and finds the flywheel."""
    spec = preset("thesis-2cyl-gas").with_changes(speed_rpm=750.0)
    r = run_flywheel_sizing(spec)
    assert r.ok, r.message
    assert "cyclic_irregularity_without_flywheel" not in r.scalars
    assert_allclose(r.scalars["cyclic_irregularity"], 1 / 200, rtol=1e-9)


def test_a_load_without_steady_state_cannot_be_sized():
    spec = preset("thesis-2cyl-gas").with_changes(load=Load(kind="constant", moment_nm=50.0))
    r = run_flywheel_sizing(spec)
    assert r.status == "failed" and "no flywheel can help" in r.message and "no steady state" in r.message


def test_bad_options_name_the_field():
    for value in (0.0, -0.01, 0.9, "1/200"):
        with pytest.raises(SpecError) as err:
            parse_options(FlywheelSizingOptions, {"target_irregularity": value})
        assert err.value.field == "options.target_irregularity"
    with pytest.raises(SpecError) as err:
        run_model("flywheel-sizing", preset("thesis-2cyl-gas"), {"step_deg": 0.7})
    assert err.value.field == "options.step_deg"


def test_runs_through_the_registry():
    r = run_model("flywheel-sizing", preset("thesis-2cyl-gas"), {"target_irregularity": 1 / 250})
    assert r.ok and r.model == "flywheel-sizing"
    for name in ("flywheel_inertia_kgm2", "excess_work_estimate_kgm2", "excess_work_j", "cyclic_irregularity"):
        assert math.isfinite(r.scalars[name])
    assert r.to_dict()["scalars"]["target_irregularity"] == 1 / 250

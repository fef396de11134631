"""Analytical dynamics (engines/analytic.py): closed forms, an independent ODE integration, the critical
speed, load kinds and bad inputs.

The references here are computed independently of the engine's spectral machinery: the slider-crank
velocity ratio ``u'`` from the textbook formula (MODEL.md), quadrature by scipy ``quad`` and time
integration by scipy ``solve_ivp``; only the gas force itself comes from engines.gas.pressure.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq, minimize_scalar

from engines.core.options import parse_options
from engines.description.cranktrain import Flywheel, Gas, Load, from_dict, to_dict
from engines.description.errors import SpecError
from engines.gas.pressure import default_tables, gas_force_n, mean_gas_moment_nm
from engines.models import run_model
from engines.presets import preset
from engines.rigid_shaft.analytic import AnalyticOptions, run_analytic

R, L, M_OSC, J_CRANK = 0.045, 0.150, 0.5, 0.006  # thesis data (Table 4)
LAM = R / L


def du(theta):
    """u'(theta) of the centric slider-crank (MODEL.md)."""
    s = np.sin(theta)
    return R * (s + LAM * s * np.cos(theta) / np.sqrt(1.0 - (LAM * s) ** 2))


def ddu(theta):
    s2 = np.sin(theta) ** 2
    return R * (np.cos(theta) + LAM * (1 - 2 * s2 + LAM**2 * s2**2) / (1 - LAM**2 * s2) ** 1.5)


def j_eff(spec, phi):
    """Reduced inertia J + m sum u'^2 (the presets have no rotating mass)."""
    j = spec.n_cylinders * J_CRANK + spec.flywheel.inertia_kgm2
    return j + M_OSC * sum(du(phi - math.radians(c.tdc_deg)) ** 2 for c in spec.cylinders)


def dj_eff(spec, phi):
    return 2 * M_OSC * sum((du(t) * ddu(t)) for t in (phi - math.radians(c.tdc_deg) for c in spec.cylinders))


def gas_moment(spec, phi):
    """Sum of the gas moments at one shaft angle [rad], gas force from engines.gas.pressure (direct synthesis)."""
    force = gas_force_n(spec, np.array([math.degrees(phi)]))[:, 0]
    return float(sum(f * du(phi - math.radians(c.tdc_deg)) for f, c in zip(force, spec.cylinders, strict=True)))


# ---------------------------------------------------------------------------------------------------------------
# Closed form without gas (eq. 17)


def one_cylinder_bare():
    return preset("thesis-1cyl-nogas").with_changes(flywheel=Flywheel(inertia_kgm2=0.0))


def test_one_cylinder_no_flywheel_matches_closed_form_eq17():
    """J = 0.006 kg m^2, 4000 rpm: w = w0 sqrt(J_eff(0) / J_eff(phi)); w0 and delta from quad of the closed form.

    Tolerance 1e-9: the model's quadrature is spectral (error ~1e-13); quad is asked for 1e-13.
    """
    spec = one_cylinder_bare()
    result = run_analytic(spec)
    assert result.ok, result.message
    phi = np.radians(result.series["shaft_deg"])
    j0 = j_eff(spec, 0.0)
    assert_allclose(j0, J_CRANK, rtol=1e-15)  # piston at rest at TDC

    # Independent initial speed: T(w0) = (1 / w0) * integral sqrt(J_eff / J_eff(0)) dphi = 2 * 60 / N.
    # The root is found by brentq on the quadrature, as the model does on its own quadrature.
    integral, _ = quad(lambda p: math.sqrt(j_eff(spec, p) / j0), 0.0, 4 * math.pi, epsabs=0, epsrel=1e-13, limit=400)
    target = 2 * 60 / spec.speed_rpm
    w0 = brentq(lambda w: integral / w - target, 1.0, 1e4, xtol=1e-14, rtol=1e-15)
    assert_allclose(result.scalars["initial_speed_rad_s"], w0, rtol=1e-9)
    assert_allclose(result.series["omega_rad_s"], w0 * np.sqrt(j0 / j_eff(spec, phi)), rtol=1e-9)

    # delta = (w_max - w_min) / w_mean: w_max at the dead centres, w_min where u'^2 peaks.
    peak = minimize_scalar(lambda p: -du(p) ** 2, bounds=(0.5, 2.0), method="bounded", options={"xatol": 1e-12})
    w_max = w0
    w_min = w0 * math.sqrt(j0 / (J_CRANK + M_OSC * du(peak.x) ** 2))
    w_mean = 4 * math.pi / target
    assert_allclose(result.scalars["omega_max_rad_s"], w_max, rtol=1e-9)
    assert_allclose(result.scalars["omega_min_rad_s"], w_min, rtol=1e-9)
    assert_allclose(result.scalars["cyclic_irregularity"], (w_max - w_min) / w_mean, rtol=1e-9)
    assert_allclose(result.scalars["mean_speed_rpm"], spec.speed_rpm, rtol=1e-12)
    assert_allclose(result.scalars["cycle_time_s"], target, rtol=1e-12)
    assert result.scalars["critical_speed_rad_s"] == 0.0  # no gas, no load: nothing to pass

    # The time at each angle: quad of 1 / w.
    for k in (90, 360, 1000):
        t_ref, _ = quad(lambda p: 1.0 / (w0 * math.sqrt(j0 / j_eff(spec, p))), 0.0, phi[k], epsrel=1e-13)
        assert_allclose(result.series["time_s"][k], t_ref, rtol=1e-10)


def test_without_gas_the_irregularity_does_not_depend_on_speed():
    """Eq. 17 scales with w0: inertia forces alone give the same delta at every speed (mass torques ~ w^2)."""
    deltas = [run_analytic(one_cylinder_bare().with_changes(speed_rpm=n)).scalars["cyclic_irregularity"]
              for n in (750.0, 4000.0, 9000.0)]
    assert_allclose(deltas, deltas[0], rtol=1e-10)


def test_two_stroke_cycle_is_one_revolution():
    spec = one_cylinder_bare().with_changes(cycle="two_stroke")
    result = run_analytic(spec)
    assert result.ok
    assert result.series["shaft_deg"].size == 720
    assert_allclose(result.scalars["cycle_time_s"], 60 / spec.speed_rpm, rtol=1e-12)
    assert_allclose(result.scalars["mean_speed_rpm"], spec.speed_rpm, rtol=1e-12)


# ---------------------------------------------------------------------------------------------------------------
# Gas: against an independent integration of the rigid equation of motion


def integrate_rigid(spec, w0, t_end, load_nm=None, damping=None):
    """J_eff phi'' + 1/2 J_eff' phi'^2 = M_G(phi) - M_L by solve_ivp (DOP853, rtol 1e-12)."""
    def rhs(t, y):
        phi, w = y
        load = damping * w if damping is not None else load_nm
        return [w, (gas_moment(spec, phi) - load - 0.5 * dj_eff(spec, phi) * w * w) / j_eff(spec, phi)]

    return solve_ivp(rhs, (0.0, t_end), [0.0, w0], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)


@pytest.mark.parametrize(("name", "flywheel"), [("thesis-2cyl-gas", 0.1), ("thesis-4cyl-gas", 0.05)])
def test_gas_speed_matches_solve_ivp(name, flywheel):
    """Reduced flywheels make the fluctuation large (delta ~ 1/25 and 1/140). The ODE starts at the model's w0
    with the load from engines.gas.pressure.mean_gas_moment_nm; after one cycle time it must be back at 720 deg and w0,
    and at every reported time agree in angle and speed to 1e-7 (the ODE's own error is ~1e-10)."""
    spec = preset(name).with_changes(flywheel=Flywheel(inertia_kgm2=flywheel))
    result = run_analytic(spec, AnalyticOptions(step_deg=2.0))
    assert result.ok, result.message
    load = float(mean_gas_moment_nm(spec).sum())
    assert_allclose(result.scalars["load_moment_nm"], load, rtol=1e-10)
    w0, period = result.scalars["initial_speed_rad_s"], result.scalars["cycle_time_s"]
    sol = integrate_rigid(spec, w0, period, load_nm=load)
    assert sol.success
    phi, w = sol.sol(result.series["time_s"])
    assert_allclose(phi, np.radians(result.series["shaft_deg"]), rtol=0, atol=1e-7)
    assert_allclose(w, result.series["omega_rad_s"], rtol=1e-7)
    assert_allclose(sol.y[:, -1], [4 * math.pi, w0], rtol=1e-8)
    # alpha: the ODE's right-hand side along its own solution
    alpha = [(gas_moment(spec, p) - load - 0.5 * dj_eff(spec, p) * v * v) / j_eff(spec, p)
             for p, v in zip(phi, w, strict=True)]
    assert_allclose(alpha, result.series["alpha_rad_s2"], rtol=0,
                    atol=1e-7 * np.abs(result.series["alpha_rad_s2"]).max())


def test_torque_is_load_plus_shaft_inertia_times_alpha():
    """Summing the crank moments F_P u' with the u' alpha term gives M_L + J alpha (J without the oscillating
    masses): the torque the rigid shaft passes on. Tolerance: round-off of differences of ~1e3 Nm terms."""
    spec = preset("thesis-2cyl-gas").with_changes(flywheel=Flywheel(inertia_kgm2=0.2))
    r = run_analytic(spec)
    j = r.scalars["shaft_inertia_kgm2"]
    assert_allclose(r.series["torque_nm"], r.scalars["load_moment_nm"] + j * r.series["alpha_rad_s2"], rtol=0,
                    atol=1e-9 * np.abs(r.series["gas_torque_nm"]).max())
    assert r.scalars["alpha_consistency_error"] < 1e-8


def test_start_angle_only_shifts_the_cycle():
    spec = preset("thesis-2cyl-gas")
    base = run_analytic(spec)
    shifted = run_analytic(spec, AnalyticOptions(start_deg=90.0))
    assert_allclose(shifted.series["shaft_deg"][0], 90.0)
    assert_allclose(shifted.scalars["initial_speed_rad_s"], base.series["omega_rad_s"][180], rtol=1e-10)
    assert_allclose(shifted.series["omega_rad_s"][:-180], base.series["omega_rad_s"][180:], rtol=1e-10)
    assert_allclose(shifted.scalars["cyclic_irregularity"], base.scalars["cyclic_irregularity"], rtol=1e-9)


# ---------------------------------------------------------------------------------------------------------------
# Critical speed and ill-posedness


def test_two_cylinder_without_flywheel_at_750_rpm_is_refused():
    spec = preset("thesis-2cyl-gas").with_changes(flywheel=Flywheel(inertia_kgm2=0.0), speed_rpm=750.0)
    r = run_analytic(spec)
    assert r.status == "failed"
    assert "critical speed" in r.message and "flywheel" in r.message and "higher speed" in r.message
    crit = r.scalars["critical_speed_rad_s"]
    assert f"{crit * 30 / math.pi:.5g} rpm" in r.message
    assert f"{r.scalars['critical_mean_speed_rpm']:.5g} rpm" in r.message
    assert r.scalars["critical_mean_speed_rpm"] > 750.0

    # Independent critical speed (eq. 63): the deepest point of V = integral (M_G - M_L) over the cycle.
    load = float(mean_gas_moment_nm(spec).sum())
    best = minimize_scalar(lambda p: quad(lambda q: gas_moment(spec, q) - load, 0.0, p, epsrel=1e-12, limit=200)[0],
                           bounds=(math.radians(350), math.radians(380)), method="bounded", options={"xatol": 1e-9})
    assert_allclose(crit, math.sqrt(-2 * best.fun / j_eff(spec, 0.0)), rtol=1e-8)

    ok = run_analytic(spec.with_changes(flywheel=Flywheel(inertia_kgm2=1.0)))
    assert ok.ok, ok.message
    assert_allclose(ok.scalars["mean_speed_rpm"], 750.0, rtol=1e-11)
    assert ok.scalars["initial_speed_rad_s"] > ok.scalars["critical_speed_rad_s"]


def test_near_the_critical_speed_the_sensitivity_is_reported_and_warned():
    """2 cylinders without flywheel: the lowest holdable mean speed is ~1475 rpm. Just above it a 1e-6 change of
    w0 moves the mean speed by far more than 0.1 rpm. The reported d(mean)/dw0 is checked against a finite
    difference of two runs (rtol 1e-3: the difference quotient's own truncation error); one pressure table keeps
    the gas curve the same at the three speeds."""
    table = [t for t in default_tables() if t.speed_rpm == 4000.0][0]
    spec = preset("thesis-2cyl-gas").with_changes(flywheel=Flywheel(inertia_kgm2=0.0),
                                                  gas=Gas(kind="table", tables=(table,)))
    far = run_analytic(spec)
    assert far.ok and not far.warnings
    near = run_analytic(spec.with_changes(speed_rpm=1600.0))
    assert near.ok, near.message
    assert near.warnings and "ill-posed" in near.warnings[0]
    assert near.scalars["mean_speed_shift_rpm"] > 0.1
    sens = near.scalars["cycle_time_sensitivity_s2_per_rad"]
    assert sens < far.scalars["cycle_time_sensitivity_s2_per_rad"] * 100
    dn = 0.01  # rpm
    w_hi = run_analytic(spec.with_changes(speed_rpm=1600.0 + dn)).scalars["initial_speed_rad_s"]
    w_lo = run_analytic(spec.with_changes(speed_rpm=1600.0 - dn)).scalars["initial_speed_rad_s"]
    slope = (2 * dn * math.pi / 30) / (w_hi - w_lo)
    assert_allclose(near.scalars["mean_speed_per_initial_speed"], slope, rtol=1e-3)
    # and dT/dw0 is the same thing seen from the cycle time: d(mean)/dw0 = -(cycle / T^2) dT/dw0
    t = near.scalars["cycle_time_s"]
    assert_allclose(near.scalars["mean_speed_per_initial_speed"], -4 * math.pi / t**2 * sens, rtol=1e-12)


# ---------------------------------------------------------------------------------------------------------------
# The thesis' qualitative results (Figures 32 / 44, eq. 68)


def test_fluctuation_falls_with_flywheel_inertia():
    """delta falls monotonically with J_F and, once J dominates J_eff, as 1 / J: delta * J is constant to a few
    per cent (the excess work is fixed at fixed speed; 1/2 J (w_max^2 - w_min^2) = dW)."""
    spec = preset("thesis-2cyl-gas")
    inertias = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
    results = [run_analytic(spec.with_changes(flywheel=Flywheel(inertia_kgm2=j))) for j in inertias]
    deltas = np.array([r.scalars["cyclic_irregularity"] for r in results])
    assert np.all(np.diff(deltas) < 0)
    totals = np.array([r.scalars["shaft_inertia_kgm2"] for r in results])
    product = deltas * totals
    assert_allclose(product[2:], product[-1], rtol=0.03)


def test_fluctuation_falls_with_speed_as_the_square_for_gas_dominated_engines():
    """Eq. 68 (J ~ P / w^3) is the constant-power reading: with P = M w it is J ~ M / w^2, i.e. at a given gas
    work per cycle delta ~ dW / (J w^2). With one speed-independent pressure table (so the gas work does not
    change) and the two-cylinder engine at low speed (the mass torques ~ w^2 are small next to the gas) delta w^2
    is constant to ~10 %, and delta falls nearly fourfold from 1000 to 2000 rpm. Without gas (above) delta does
    not depend on speed at all: the cube law is no universal rule but the gas-dominated limit at constant power."""
    table = [t for t in default_tables() if t.speed_rpm == 2000.0][0]
    spec = preset("thesis-2cyl-gas").with_changes(gas=Gas(kind="table", tables=(table,)))
    speeds = np.array([1000.0, 1500.0, 2000.0])
    deltas = np.array([run_analytic(spec.with_changes(speed_rpm=n)).scalars["cyclic_irregularity"] for n in speeds])
    assert np.all(np.diff(deltas) < 0)
    scaled = deltas * speeds**2
    assert_allclose(scaled, scaled[0], rtol=0.1)
    assert 3.5 < deltas[0] / deltas[-1] < 4.5


# ---------------------------------------------------------------------------------------------------------------
# Load kinds


def test_constant_load_other_than_the_mean_reports_the_drift():
    spec = preset("thesis-2cyl-gas")
    mean = float(mean_gas_moment_nm(spec).sum())
    r = run_analytic(spec.with_changes(load=Load(kind="constant", moment_nm=mean - 1.0)))
    assert r.status == "failed"
    assert "no steady state" in r.message and "rises" in r.message
    # 1 Nm surplus over 4 pi: dE = 4 pi J; from w0 = w_N at TDC (J_eff = J) the speed rises to sqrt(w^2 + 2 dE / J)
    j = r.scalars["shaft_inertia_kgm2"]
    w = spec.omega_rad_s
    assert_allclose(r.scalars["energy_drift_per_cycle_j"], 4 * math.pi, rtol=1e-9)
    assert_allclose(r.scalars["speed_drift_per_cycle_rpm"], (math.sqrt(w**2 + 8 * math.pi / j) - w) * 30 / math.pi,
                    rtol=1e-8)
    lower = run_analytic(spec.with_changes(load=Load(kind="constant", moment_nm=mean + 5.0)))
    assert lower.status == "failed" and "falls" in lower.message


def test_constant_load_equal_to_the_mean_is_steady():
    """Equal within the stated tolerance (1e-9 of the peak gas moment): the same answer as 'mean_gas'."""
    spec = preset("thesis-2cyl-gas")
    base = run_analytic(spec)
    mean = base.scalars["load_moment_nm"]
    same = run_analytic(spec.with_changes(load=Load(kind="constant", moment_nm=mean * (1 + 1e-12))))
    assert same.ok, same.message
    assert_allclose(same.series["omega_rad_s"], base.series["omega_rad_s"], rtol=1e-10)


def test_no_load_with_gas_has_no_steady_state():
    r = run_analytic(preset("thesis-2cyl-gas").with_changes(load=Load(kind="none")))
    assert r.status == "failed" and "no load" in r.message and "rises" in r.message


def test_damping_load_converges_to_the_balance_speed():
    """thesis-1cyl-gas: b = M_mean / w_N, rounded to 6 digits. The periodic solution's angle-mean load equals the
    mean gas moment (the balance), its mean speed is the nominal one to the rounding of b (~1e-5), and it
    agrees with solve_ivp over one cycle to 1e-7."""
    spec = preset("thesis-1cyl-gas")
    r = run_analytic(spec, AnalyticOptions(step_deg=2.0))
    assert r.ok, r.message
    b = spec.load.coefficient_nms_per_rad
    mean_gas = float(mean_gas_moment_nm(spec).sum())
    assert_allclose(b * r.series["omega_rad_s"].mean(), mean_gas, rtol=1e-9)
    assert_allclose(r.scalars["mean_speed_rpm"], spec.speed_rpm, rtol=2e-5)
    assert not r.warnings
    sol = integrate_rigid(spec, r.scalars["initial_speed_rad_s"], r.scalars["cycle_time_s"], damping=b)
    phi, w = sol.sol(r.series["time_s"])
    assert_allclose(w, r.series["omega_rad_s"], rtol=1e-7)
    assert_allclose(sol.y[:, -1], [4 * math.pi, r.scalars["initial_speed_rad_s"]], rtol=1e-8)

    half = run_analytic(spec.with_changes(load=Load(kind="damping", coefficient_nms_per_rad=b / 2)))
    assert half.ok
    assert_allclose(half.scalars["mean_speed_rpm"], 2 * spec.speed_rpm, rtol=1e-3)
    assert any("damping load balances" in w for w in half.warnings)


def test_damping_load_without_gas_runs_down():
    spec = preset("thesis-1cyl-nogas").with_changes(load=Load(kind="damping", coefficient_nms_per_rad=0.1))
    r = run_analytic(spec)
    assert r.status == "failed" and "runs down" in r.message


# ---------------------------------------------------------------------------------------------------------------
# Bad inputs and the result contract


def test_bad_inputs_name_the_field():
    spec = preset("thesis-2cyl-gas")
    with pytest.raises(SpecError) as err:
        spec.with_changes(speed_rpm=0.0)
    assert err.value.field == "speed_rpm"
    data = to_dict(spec)
    data["flywheel"]["inertia_kgm2"] = -1.0
    with pytest.raises(SpecError) as err:
        from_dict(data)
    assert err.value.field == "flywheel.inertia_kgm2"
    with pytest.raises(SpecError) as err:
        run_model("analytic", spec, {"step_deg": 0.7})
    assert err.value.field == "options.step_deg"
    with pytest.raises(SpecError) as err:
        parse_options(AnalyticOptions, {"start_deg": 1000})
    assert err.value.field == "options.start_deg"


def test_result_contract():
    spec = preset("thesis-4cyl-gas")
    r = run_model("analytic", spec)
    assert r.ok and r.model == "analytic"
    n = 1440
    for name in ("shaft_deg", "time_s", "omega_rad_s", "alpha_rad_s2", "free_force_vertical_n",
                 "free_force_horizontal_n", "torque_nm"):
        assert r.series[name].shape == (n,), name
    assert len(r.cylinders) == 4 and r.cylinders[0]["piston_acceleration_m_s2"].shape == (n,)
    for name in ("mean_speed_rpm", "cyclic_irregularity", "omega_min_rad_s", "omega_max_rad_s", "load_moment_nm",
                 "initial_speed_rad_s", "critical_speed_rad_s", "cycle_time_s", "shaft_inertia_kgm2",
                 "cycle_time_sensitivity_s2_per_rad", "free_force_vertical_max_n", "free_force_vertical_min_n",
                 "free_force_vertical_amplitude_n", "torque_mean_nm"):
        assert math.isfinite(r.scalars[name]), name
    assert r.scalars["omega_min_rad_s"] <= r.series["omega_rad_s"].min()
    assert r.scalars["omega_max_rad_s"] >= r.series["omega_rad_s"].max()
    assert_allclose(r.scalars["torque_mean_nm"], r.scalars["load_moment_nm"], rtol=1e-9)
    data = r.to_dict()
    assert data["status"] == "succeeded" and len(data["series"]["cylinders"]) == 4
    assert isinstance(data["series"]["omega_rad_s"][0], float)

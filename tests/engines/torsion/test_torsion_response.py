"""Forced response at one speed: static moments (thesis 5.4.2, 5.5.2), agreement with time integration, contract."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from backend.cli import main
from engines.description.cranktrain import Flywheel, Load, to_dict
from engines.description.errors import SpecError
from engines.gas.pressure import mean_gas_moment_nm
from engines.kinetostatic.model import crank_moments_nm, shaft_grid_deg
from engines.models import model_options, run_model
from engines.presets import thesis_2cyl_gas, thesis_2cyl_nogas, thesis_4cyl_gas
from engines.torsion.chain import cycle_spectrum, equivalent_model
from engines.torsion.response import FrequencyOptions, run_frequency


def test_thesis_5_4_2_two_cylinder_static_moment():
    spec = thesis_2cyl_gas()
    gas = mean_gas_moment_nm(spec)
    assert gas[1] == pytest.approx(45.5, abs=0.5)
    # The kinetostatic mean of a crank moment is the mean gas moment: the mass moment is the rate of change of a
    # kinetic energy, mean 0 (to 1e-11 relative on the 0.5-degree grid).
    include = run_frequency(spec, FrequencyOptions())
    assert_allclose(include.scalars["section_moment_mean_nm"], [gas[1]], rtol=1e-9)
    assert_allclose(include.series["section_moment_nm"][0].mean(), gas[1], rtol=1e-9)
    exclude = run_frequency(spec, FrequencyOptions(static_moments="exclude"))
    assert exclude.scalars["section_moment_mean_nm"] == [0.0]
    assert_allclose(exclude.series["section_moment_nm"][0].mean(), 0.0, atol=1e-9)
    # Order 0 only shifts the curve (Figure 38): the vibration is the same.
    assert_allclose(include.series["section_moment_nm"][0] - gas[1], exclude.series["section_moment_nm"][0],
                    atol=1e-9 * gas[1])
    assert_allclose(include.scalars["section_moment_amplitude_nm"], exclude.scalars["section_moment_amplitude_nm"],
                    rtol=1e-12)


def test_thesis_5_5_2_four_cylinder_static_moments_3_2_1():
    spec = thesis_4cyl_gas()
    gas = mean_gas_moment_nm(spec)
    result = run_frequency(spec)
    assert_allclose(result.scalars["section_moment_mean_nm"], [gas[1:].sum(), gas[2:].sum(), gas[3]], rtol=1e-9)
    assert_allclose(result.scalars["section_moment_mean_nm"], np.array([3, 2, 1]) * gas[0], rtol=1e-9)
    assert_allclose(result.scalars["twist_mean_rad"], np.array([3, 2, 1]) * gas[0] / 4e5, rtol=1e-9)
    assert result.scalars["load_moment_nm"] == pytest.approx(gas.sum(), rel=1e-9)
    assert result.warnings == []
    exclude = run_frequency(spec, FrequencyOptions(static_moments="exclude"))
    assert exclude.scalars["section_moment_mean_nm"] == [0.0] * 3


def _integrate(spec, options: FrequencyOptions, cycles: int, y0=None):
    """Time integration of the same linear chain, excited by the same truncated Fourier series."""
    model = equivalent_model(spec, options.resolved_inertia_model)
    grid = shaft_grid_deg(spec, options.step_deg)
    eps = cycle_spectrum(crank_moments_nm(spec, grid), options.harmonics)  # (n_cyl, H + 1)
    omega = spec.omega_rad_s
    big_omega = omega * 360.0 / spec.cycle_deg
    k_n = np.arange(1, options.harmonics + 1)
    n = model.n_dof
    m_inv, k, c = 1.0 / model.inertia_kgm2, model.K(), model.C()
    mean = np.zeros(n)
    mean[model.crank_dof] = eps[:, 0].real
    mean[model.load_dof] -= eps[:, 0].real.sum()  # mean_gas load: a constant moment on crank 1

    def rhs(t, y):
        phase = np.exp(1j * big_omega * t * k_n)
        f = mean.copy()
        f[model.crank_dof] += (eps[:, 1:] * phase).real.sum(axis=1)
        return np.concatenate([y[n:], m_inv * (f - k @ y[:n] - c @ y[n:])])

    period = 2 * np.pi / big_omega
    t_eval = (cycles - 1) * period + np.deg2rad(grid) / omega
    y0 = np.zeros(2 * n) if y0 is None else y0
    sol = solve_ivp(rhs, (0.0, cycles * period), y0, method="DOP853", rtol=1e-10, atol=1e-13, t_eval=t_eval)
    assert sol.success
    return model, sol.y


def test_forced_response_equals_time_integration_two_cylinders():
    # Started at rest; the transient decays as exp(-zeta w_n t) with zeta w_n = 155 1/s: after 5 cycles (0.15 s)
    # it is below exp(-23). Integrator error (rtol 1e-10) is far below the 0.1 % asked for: we bound the error by
    # 1e-6 of the peak-to-peak value (measured: 3e-10), which a wrong sign or phase convention would break.
    spec = thesis_2cyl_gas()
    options = FrequencyOptions()
    result = run_frequency(spec, options)
    model, y = _integrate(spec, options, cycles=5)
    twist = y[1] - y[0]
    moment = 4e5 * twist + 2.0 * (y[3] - y[2])
    ref = result.series["section_moment_nm"][0]
    assert np.max(np.abs(moment - ref)) < 1e-6 * np.ptp(ref)
    assert np.max(np.abs(twist - result.series["twist_rad"][0])) < 1e-6 * np.ptp(result.series["twist_rad"][0])
    # Speeds agree up to the rigid-body drift left by the start at rest (a constant).
    for d in range(2):
        speed = spec.omega_rad_s + y[2 + d]
        diff = speed - result.series["crank_speed_rad_s"][d]
        fluct = np.ptp(result.series["crank_speed_rad_s"][d])
        assert np.max(np.abs(diff - diff.mean())) < 1e-6 * fluct


def test_forced_response_is_periodic_solution_four_cylinders_exact_mean():
    # Periodic shooting: starting at the frequency-domain state, one cycle of time integration stays on it
    # (measured deviation 2e-9 of the peak-to-peak value; bound 1e-6).
    spec = thesis_4cyl_gas()
    options = FrequencyOptions(inertia_model="exact_mean")
    result = run_frequency(spec, options)
    phi = np.array([c["deflection_rad"][0] for c in result.cylinders])
    speed = np.array([s[0] for s in result.series["crank_speed_rad_s"]]) - spec.omega_rad_s
    _, y = _integrate(spec, options, cycles=1, y0=np.concatenate([phi, speed]))
    for s in range(3):
        moment = 4e5 * (y[s + 1] - y[s]) + 2.0 * (y[4 + s + 1] - y[4 + s])
        ref = result.series["section_moment_nm"][s]
        assert np.max(np.abs(moment - ref)) < 1e-6 * np.ptp(ref)


def test_dominant_orders_are_the_spectrum_of_the_section_moment():
    spec = thesis_4cyl_gas()
    result = run_frequency(spec)
    for s, row in enumerate(result.scalars["dominant_orders"]):
        amp = np.abs(cycle_spectrum(result.series["section_moment_nm"][s], 50))
        assert len(row) == 5
        assert [d["amplitude_nm"] for d in row] == sorted((d["amplitude_nm"] for d in row), reverse=True)
        for d in row:
            assert_allclose(d["amplitude_nm"], amp[int(round(2 * d["order"]))], rtol=1e-9)
        assert row[0]["amplitude_nm"] == pytest.approx(amp[1:].max(), rel=1e-12)


def test_separate_flywheel_shaft_carries_the_load():
    """A flywheel on its own shaft is the load end of the chain (the load leaves the engine through it): its shaft
    carries the whole mean gas moment, crank 1-crank 2 the mean moment of crank 2 (MODEL.md: a section carries the
    mean moments of the cranks on its far side from the load)."""
    spec = thesis_2cyl_gas().with_changes(flywheel=Flywheel(inertia_kgm2=1.0, stiffness_nm_per_rad=2e5))
    result = run_frequency(spec)
    assert result.scalars["dof_names"] == ["flywheel", "crank 1", "crank 2"]
    gas = mean_gas_moment_nm(spec)
    assert result.scalars["flywheel_section_moment_mean_nm"] == pytest.approx(gas.sum(), rel=1e-9)
    # The crankshaft sections come first (unchanged), the flywheel shaft is appended (issue 14: every section).
    assert result.scalars["section_names"] == ["crank 1-crank 2", "flywheel-crank 1"]
    assert_allclose(result.scalars["section_moment_mean_nm"], [gas[1], gas.sum()], rtol=1e-9)
    assert len(result.series["section_moment_nm"]) == 2 and "flywheel_speed_rad_s" in result.series
    assert_allclose(result.series["section_moment_nm"][1], result.series["flywheel_section_moment_nm"])
    assert len(result.scalars["natural_frequencies_hz"]) == 2


def test_unbalanced_load_warns_and_keeps_dalembert_moments():
    spec = thesis_2cyl_gas().with_changes(load=Load(kind="none"))
    result = run_frequency(spec)
    assert result.ok and "does not balance" in result.warnings[0]
    j = result.scalars["inertias_kgm2"]
    alpha = result.scalars["shaft_acceleration_rad_s2"]
    m2 = mean_gas_moment_nm(spec)[1]
    assert_allclose(alpha, 2 * m2 / sum(j), rtol=1e-9)
    assert_allclose(result.scalars["section_moment_mean_nm"], [m2 - j[1] * alpha], rtol=1e-9)


def test_options_and_registry():
    assert model_options("frequency", {"frahme": False}).resolved_inertia_model == "crank_only"
    assert model_options("frequency", {"inertia_model": "exact_mean"}).resolved_inertia_model == "exact_mean"
    for bad, field in [({"static_moments": "drop"}, "options.static_moments"),
                       ({"harmonics": 0}, "options.harmonics"),
                       ({"frahme": False, "inertia_model": "frahme"}, "options.inertia_model"),
                       ({"frahme": "yes"}, "options.frahme")]:
        with pytest.raises(SpecError) as err:
            model_options("frequency", bad)
        assert err.value.field == field
    with pytest.raises(SpecError, match="options.harmonics"):
        run_model("frequency", thesis_2cyl_gas(), {"harmonics": 360, "step_deg": 2.0})
    cancelled = run_model("frequency", thesis_2cyl_gas(), {}, progress=lambda f, m: False)
    assert cancelled.status == "cancelled"


def test_result_contract_and_json():
    result = run_model("frequency", thesis_2cyl_nogas(), {"frahme": False})
    assert result.ok
    data = json.loads(json.dumps(result.to_dict()))
    sc, se = data["scalars"], data["series"]
    assert sc["natural_frequencies_hz"] == pytest.approx([1303.364], rel=1e-6)
    assert len(sc["damping_ratios"]) == 1 and len(sc["mode_shapes"]) == 1 and len(sc["mode_shapes"][0]) == 2
    for name in ("shaft_deg", "omega_rad_s"):
        assert len(se[name]) == 1440
    for name in ("section_moment_nm", "twist_rad"):
        assert len(se[name]) == 1 and len(se[name][0]) == 1440
    assert len(se["crank_speed_rad_s"]) == 2 and len(se["cylinders"]) == 2
    assert sc["section_moment_mean_nm"] == pytest.approx([0.0], abs=1e-9)  # no gas: the mass moments have mean 0


def test_cli(tmp_path, capsys):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(to_dict(thesis_2cyl_gas())))
    out = tmp_path / "out.json"
    code = main(["run", str(path), "--model", "frequency", "-o", "frahme=false", "-o", "static_moments=exclude",
                 "-o", "harmonics=50", "--out", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    assert data["scalars"]["section_moment_mean_nm"] == [0.0]
    assert data["scalars"]["natural_frequencies_hz"] == pytest.approx([1303.364], rel=1e-6)
    assert main(["run", str(path), "--model", "frequency", "-o", "static_moments=nope"]) == 2
    assert "options.static_moments" in capsys.readouterr().err


def test_agreement_with_mbs_thesis_5_4_2():
    """Issue 6 / thesis 5.4.2: section moment of thesis-2cyl-gas, J_F = 1, order 0 included and Frahme on,
    within 3 % rms of the MBS amplitude. The remaining difference is the frequency model's linearisation
    (Frahme's constant inertia, constant-speed excitation) — cause E of Table 14."""
    from engines.cranktrain_mbs.options import MbsOptions
    from engines.cranktrain_mbs.steady import run_mbs

    spec = thesis_2cyl_gas()
    mbs = run_mbs(spec, MbsOptions(steps_per_rev=400, settle_cycles=2))
    assert mbs.ok, mbs.message
    freq = run_frequency(spec, FrequencyOptions(step_deg=360 / 400))
    t_mbs = np.asarray(mbs.series["section_moment_nm"][0])
    t_freq = np.asarray(freq.series["section_moment_nm"][0])
    amplitude = 0.5 * np.ptp(t_mbs)
    assert np.sqrt(np.mean((t_freq - t_mbs) ** 2)) / amplitude < 0.03

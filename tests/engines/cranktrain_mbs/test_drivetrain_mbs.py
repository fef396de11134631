"""The drivetrain of issue 14 in the cranktrain MBS, against routes that do not share its code.

- Mendes et al. (2008) six-cylinder diesel: MBS (auto step) against the frequency-domain model at 1200 rpm,
  1800 rpm and 2160 rpm (the frequency sweep's peak: the first mode, 216.6 Hz, excited by order 6).
  The classic frequency model leaves out physics the MBS has: the slider-crank's varying inertia and the gas
  moment at the vibrating crank angle. Against it the MBS was 2.6 % (crank sections) and 7.3 % (free end) off
  in range; the difference is first order in the gas moment: with light pistons, the gas scaled to 5 % and the
  same viscous dampers the two agree within 0.5 % of every crank section's range (test). The parametric frequency model
  (``parametric=True``: those terms linearised, harmonic balance; checked against a shooting solution in
  ``tests/engines/torsion/test_periodic.py``) is the same model as the MBS up to the loss factor: hysteretic
  per harmonic there, fitted viscous section dampers in the MBS (``drivetrain.LOSS_FACTOR_RULE``), compared
  up to order 60: the MBS's crank moments (gas force times the lever) carry orders above the gas curve's 25,
  which the free end feels (at order 25 the free-end sections differ by 2.3 %, pointwise 3.2 %). Measured
  (ranges, peak-to-peak): crankshaft and flywheel sections within 0.27 %, the free-end sections within 1.41 %
  (their ranges are a fifteenth of the crank sections'); pointwise on a common time base within 0.82 % and
  1.86 % of the range. Each run is steady: one load iteration, mean speed within 0.0003 %.
- Dual-mass flywheel: the twist-vs-moment loop of the arc spring lies on the one spring curve
  (:func:`engines.core.dual_mass.spring_moment_nm`) within the friction band, with both stages and the stop
  visited when the operating point sits near the breaks; and the arc spring's moment read off the
  secondary's equation of motion (``J_s a_s`` plus the clutch moment, no force element code) agrees.
- The viscous-damper preset runs, and the result names its elements and sections as the frequency model.
"""

import dataclasses
import math

import numpy as np
import pytest

from engines.core import dual_mass as curve
from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import run_mbs
from engines.description.drivetrain import SpringStage
from engines.presets import preset
from engines.torsion.response import FrequencyOptions, run_frequency
from tests.engines.mendes_cases import light_scaled, viscous_mendes

MENDES_SPEEDS = (1200.0, 1800.0, 2160.0)  # 2160 rpm: the frequency sweep's peak (order 6 on mode 1)
COMPARED_HARMONICS = 120  # the MBS's crank moments (gas force x lever) carry orders above the gas curve's 25
CRANK_RANGE, FREE_END_RANGE = 0.006, 0.02  # tolerances on the ranges (measured 0.27 %, 1.41 %)
CRANK_POINTWISE, FREE_END_POINTWISE = 0.012, 0.025  # pointwise, of the range (measured 0.82 %, 1.86 %)
SETTLE_LINEAR = 6  # the flywheel shaft undamped: the first mode decays slower than with the loss factors
LINEAR_LIMIT = 0.005  # light pistons, gas at 5 %: MBS against the classic model, of a crank section's range


def _on_time_base(mbs, frequency, k):
    """The MBS section moment k and the frequency model's at the MBS's times (nominal rotation at the mean speed)."""
    angle = np.asarray(mbs.series["time_s"]) * 6.0 * mbs.scalars["mean_speed_rpm"]
    theirs = np.interp(angle, frequency.series["shaft_deg"], frequency.series["section_moment_nm"][k],
                       period=frequency.spec.cycle_deg)
    return np.asarray(mbs.series["section_moment_nm"][k]), theirs


@pytest.mark.slow
@pytest.mark.parametrize("speed", MENDES_SPEEDS)
def test_mendes_mbs_agrees_with_the_frequency_model(speed):
    spec = preset("mendes-2008-i6-diesel").with_changes(speed_rpm=speed)
    mbs = run_mbs(spec, MbsOptions(settle_cycles=2, error_estimate=False))
    assert mbs.ok, mbs.message
    frequency = run_frequency(spec, FrequencyOptions(parametric=True, harmonics=COMPARED_HARMONICS, step_deg=0.5))
    assert mbs.scalars["section_names"] == frequency.scalars["section_names"]
    assert mbs.scalars["element_names"] == frequency.scalars["element_names"]
    assert mbs.scalars["loss_factor_reference_hz"] == pytest.approx(frequency.scalars["natural_frequencies_hz"][0],
                                                                    rel=0.02)
    assert any("loss factors are modelled as viscous" in w for w in mbs.warnings)
    for k, name in enumerate(frequency.scalars["section_names"]):
        ours, theirs = _on_time_base(mbs, frequency, k)
        span = np.ptp(theirs)
        free_end = name in ("crank 6-gear train", "gear train-pulley")
        assert abs(np.ptp(ours) / span - 1.0) < (FREE_END_RANGE if free_end else CRANK_RANGE), name
        assert np.abs(ours - theirs).max() < (FREE_END_POINTWISE if free_end else CRANK_POINTWISE) * span, name
        assert abs(ours.mean() - theirs.mean()) < 0.01 * span, name


@pytest.mark.slow
@pytest.mark.parametrize("speed", MENDES_SPEEDS)
def test_in_the_linear_limit_the_mbs_equals_the_classic_frequency_model(speed):
    """Light pistons, 5 % of the gas pressure, loss factors as the same viscous dampers in both models: what
    separates the MBS from the classic model is gone."""
    spec = light_scaled(viscous_mendes(speed), 0.05)
    mbs = run_mbs(spec, MbsOptions(settle_cycles=SETTLE_LINEAR, error_estimate=False))
    assert mbs.ok, mbs.message
    frequency = run_frequency(spec, FrequencyOptions(inertia_model="exact_mean", step_deg=0.5))
    for k, name in enumerate(frequency.scalars["section_names"]):
        if name in ("crank 6-gear train", "gear train-pulley"):
            continue  # moments of a few Nm: their range is the damping's, not the model's (the test above)
        ours, theirs = _on_time_base(mbs, frequency, k)
        assert abs(np.ptp(ours) / np.ptp(theirs) - 1.0) < LINEAR_LIMIT, name


BREAK_DEG, STOP_DEG = 28.1, 28.7  # the steady swing of the preset's DMF is 27.8-29.0 deg (measured): a third
# of the cycle below the break, between, above the stop


def _dmf_near_the_breaks():
    """The DMF preset with the first break and the stop placed where the operating point swings across them."""
    spec = preset("example-i4-dual-mass-flywheel")
    dmf = dataclasses.replace(spec.flywheel.dual_mass, stop_deg=STOP_DEG,
                              spring_stages=(SpringStage(until_deg=BREAK_DEG, stiffness_nm_per_rad=300.0),
                                             SpringStage(until_deg=STOP_DEG, stiffness_nm_per_rad=1500.0)))
    return spec.with_changes(flywheel=dataclasses.replace(spec.flywheel, dual_mass=dmf))


@pytest.mark.slow
def test_dual_mass_loop_lies_on_the_spring_curve_and_visits_stages_and_stop():
    spec = _dmf_near_the_breaks()
    dmf = spec.flywheel.dual_mass
    result = run_mbs(spec, MbsOptions(settle_cycles=2, error_estimate=False))
    assert result.ok, result.message
    twist = np.asarray(result.series["dual_mass_twist_rad"])
    moment = np.asarray(result.series["dual_mass_moment_nm"])
    rate = np.gradient(twist, np.asarray(result.series["time_s"]))
    off = moment - curve.spring_moment_nm(dmf, twist) - dmf.damping_nms_per_rad * rate
    assert np.abs(off).max() <= dmf.friction_nm * 1.02  # the friction band (the rate by differences)
    assert np.abs(off).max() >= 0.9 * dmf.friction_nm  # the friction does act: a hysteresis loop
    first, stop = math.radians(BREAK_DEG), math.radians(STOP_DEG)
    assert np.mean(twist < first) > 0.1 and np.mean((twist > first) & (twist < stop)) > 0.1
    assert np.mean(twist > stop) > 0.05  # the end stop engages
    assert result.scalars["section_names"][4] == "flywheel secondary-flywheel primary"


def test_arc_spring_moment_from_the_secondary_equation_of_motion():
    """``J_s a_s = T_dmf - T_clutch``: the arc spring's moment from accelerations and the clutch spring alone,
    on the spring curve within the friction and damping band."""
    from engines.cranktrain_mbs.assembly import build_model
    from engines.mbs import recover, simulate

    spec = _dmf_near_the_breaks()
    dmf, load = spec.flywheel.dual_mass, spec.load
    model = build_model(spec, spec.omega_rad_s)
    sim = recover(simulate(model.system, 0.05, 60.0 / spec.speed_rpm / 2000))
    assert sim.success
    secondary, primary, driveline = "flywheel_secondary", "flywheel", "driveline"
    alpha = sim.a[:, sim.assembly.coordinate_index[(secondary, "theta")]]
    clutch = (load.stiffness_nm_per_rad * (sim.coordinate(secondary) - sim.coordinate(driveline))
              + load.damping_nms_per_rad * (sim.velocity(secondary) - sim.velocity(driveline)))
    arc = dmf.secondary_inertia_kgm2 * alpha + clutch
    twist = sim.coordinate(primary) - sim.coordinate(secondary)
    rate = sim.velocity(primary) - sim.velocity(secondary)
    off = arc - curve.spring_moment_nm(dmf, twist) - dmf.damping_nms_per_rad * rate
    assert np.abs(off).max() <= dmf.friction_nm * (1.0 + 1e-6)
    assert np.degrees(twist).max() > 20.0  # the start carries the mean moment on the spring (pre-twisted)


def test_deadband_stages_sum_to_the_spring_curve():
    dmf = preset("example-i4-dual-mass-flywheel").flywheel.dual_mass
    twist = np.linspace(-1.0, 1.0, 4001)
    total = sum(k * np.sign(twist) * np.maximum(np.abs(twist) - gap, 0.0) for gap, k in curve.deadband_stages(dmf))
    np.testing.assert_allclose(total, curve.spring_moment_nm(dmf, twist), atol=1e-9)


def test_viscous_damper_preset_runs_and_names_its_chain():
    spec = preset("example-i6-viscous-damper")
    result = run_mbs(spec, MbsOptions(steps_per_rev=800, settle_cycles=0, error_estimate=False))
    assert result.ok, result.message
    frequency = run_frequency(spec)
    assert result.scalars["section_names"] == frequency.scalars["section_names"]
    assert result.scalars["section_names"][-1] == "pulley-viscous damper"
    assert len(result.series["section_moment_nm"]) == len(frequency.scalars["section_names"])
    ring = np.asarray(result.series["section_moment_nm"][-1])
    assert np.all(np.isfinite(ring)) and np.ptp(ring) > 0.0  # the fluid couples the ring: damping only
    assert abs(np.mean(ring)) < 0.05 * np.ptp(ring)


def test_dual_mass_elements_run_the_same_on_both_paths():
    from engines.cranktrain_mbs.assembly import build_model
    from engines.mbs import simulate
    from engines.mbs.integrator import numba_available

    if not numba_available():
        pytest.skip("compiled path off")
    spec = _dmf_near_the_breaks()
    system = build_model(spec, spec.omega_rad_s).system
    h = 60.0 / spec.speed_rpm / 2000
    a, b = (simulate(system, 300 * h, h, path=path) for path in ("numpy", "compiled"))
    assert a.success and b.success and b.path == "compiled"
    np.testing.assert_allclose(b.q, a.q, atol=1e-9)

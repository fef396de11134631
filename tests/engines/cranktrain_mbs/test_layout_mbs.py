"""MBS of shared crank pins, counterweights and balance shafts against the kinetostatic loads (constant speed), and
per-throw crank inertias of shared pins against hand sums, the rigid shaft and the frequency model."""

from dataclasses import replace

import numpy as np
import pytest

from engines.cranktrain_mbs.assembly import build_model
from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import run_mbs
from engines.kinetostatic.model import KinetostaticOptions, run_kinetostatic
from engines.models import run_model
from engines.presets import preset
from engines.rigid_shaft.energy import shaft_inertia_kgm2

STEPS = 200  # steps per revolution; at constant speed the MBS is exact up to the Newton tolerance


def both(name):
    spec = preset(name)
    mbs = run_mbs(spec, MbsOptions(constant_speed=True, settle_cycles=0, steps_per_rev=STEPS))
    assert mbs.ok, mbs.message
    kin = run_kinetostatic(spec, KinetostaticOptions(step_deg=360 / STEPS))
    return spec, mbs, kin


def close(a, b, scale, rtol=1e-9):
    np.testing.assert_allclose(np.asarray(a), np.asarray(b), atol=rtol * scale)


@pytest.mark.parametrize("name", ["example-vtwin90", "example-v8-crossplane", "example-i4-lanchester"])
def test_constant_speed_mbs_equals_the_kinetostatic_bearing_loads(name):
    """Rods sharing a pin, a counterweight (V-twin) and Lanchester shafts (inline four): main-bearing and
    big-end loads and free forces agree to 1e-9 of their amplitude (the rods' inertia is two-mass exact)."""
    spec, mbs, kin = both(name)
    main_m, main_k = mbs.series["main_bearing_force_vertical_n"], kin.series["main_bearing_force_vertical_n"]
    assert len(main_m) == len(main_k) == spec.n_cranks + 1
    scale = max(np.abs(main_k).max(), 1.0)
    close(main_m, main_k, scale)
    close(mbs.series["main_bearing_force_horizontal_n"], kin.series["main_bearing_force_horizontal_n"], scale)
    for k in range(spec.n_cylinders):
        for name_ in ("big_end_force_vertical_n", "big_end_force_horizontal_n"):
            close(mbs.cylinders[k][name_], kin.cylinders[k][name_], scale)
    for name_ in ("free_force_vertical_n", "free_force_horizontal_n"):
        close(mbs.series[name_], kin.series[name_], max(np.abs(kin.series[name_]).max(), 1.0))
    for name_ in ("free_moment_transverse_nm", "free_moment_vertical_nm"):
        close(mbs.series[name_], kin.series[name_], max(np.abs(kin.series[name_]).max(), 1.0))


V8_CRANK_INERTIAS = (0.015, 0.012, 0.009, 0.006)  # Unequal, per throw (crank 1 at the flywheel).


def v8_with_crank_inertias(inertias=V8_CRANK_INERTIAS, speed_rpm: float | None = None):
    spec = preset("example-v8-crossplane")
    spec = spec.with_changes(crankshaft=replace(spec.crankshaft, crank_inertias_kgm2=inertias))
    return spec.with_changes(speed_rpm=speed_rpm) if speed_rpm else spec


def test_per_crank_inertias_of_shared_pins_sit_on_their_crank_bodies():
    """crankshaft.crank_inertias_kgm2 is one value per throw (four for the V8's eight cylinders): crank body j's
    inertia about the shaft axis is the given value, its unbalanced mass and counterweights at the pin radius, and
    the flywheel on crank 1 (by hand from the description); the bodies with the rods' big-end shares sum to the
    rigid shaft's inertia (engines.rigid_shaft)."""
    spec = v8_with_crank_inertias()
    assert spec.shares_throws and spec.n_cranks == 4 and spec.n_cylinders == 8
    model = build_model(spec, spec.omega_rad_s)
    m, g = spec.masses, spec.geometry
    r = g.crank_radius_m
    polar = []
    for j in range(1, 5):
        body = model.system.bodies[f"crank{j}"]
        polar.append(body.inertia + body.mass * (body.x**2 + body.y**2))
        counterweights = sum(cw.mass_radius_kgm for cw in spec.balancing.counterweights if cw.throw == j - 1)
        by_hand = V8_CRANK_INERTIAS[j - 1] + m.crank_rotating_kg * r * r + counterweights * r
        by_hand += spec.flywheel.inertia_kgm2 if j == 1 else 0.0
        assert polar[-1] == pytest.approx(by_hand, rel=1e-12)
    big_end = m.rod_kg * (1.0 - m.rod_cg_from_big_end_m / g.rod_length_m) * r * r
    assert sum(polar) + spec.n_cylinders * big_end == pytest.approx(shaft_inertia_kgm2(spec), rel=1e-12)


@pytest.mark.slow  # a steady state at 1250 rpm: 3-4 s compiled
def test_per_crank_inertias_of_shared_pins_against_the_frequency_model():
    """The V8 with unequal throw inertias at 1250 rpm (below its resonances): MBS steady-state section moments
    against the frequency model's within 1 % in range and 2 % of the range pointwise (measured 0.16 % and 0.8 %;
    the preset's equal inertias: 0.4 % and 1.1 %). The throws' order matters: the frequency model with the
    inertias reversed swings 19 % more, so a misplaced inertia fails the comparison."""
    spec = v8_with_crank_inertias(speed_rpm=1250.0)
    freq = run_model("frequency", spec)
    mbs = run_model("mbs", spec, {"error_estimate": False})
    reversed_ = run_model("frequency", v8_with_crank_inertias(V8_CRANK_INERTIAS[::-1], 1250.0))
    assert freq.ok and mbs.ok and reversed_.ok, (freq.message, mbs.message)
    for ours, theirs in zip(mbs.series["section_moment_nm"], freq.series["section_moment_nm"], strict=True):
        reference = np.interp(mbs.series["shaft_deg"], freq.series["shaft_deg"], theirs, period=spec.cycle_deg)
        span = np.ptp(ours)
        assert abs(np.ptp(reference) - span) < 0.01 * span
        assert np.max(np.abs(ours - reference)) < 0.02 * span
    assert np.ptp(reversed_.series["section_moment_nm"][0]) > 1.1 * np.ptp(mbs.series["section_moment_nm"][0])

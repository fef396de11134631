"""Balance shafts of any speed ratio in the running (not constant-speed) cranktrain MBS, geared to crank 1.

A balance shaft's unbalance force goes to its bearing, so torsionally the shaft is its inertia about its axis
reduced to crank 1 by the gear: ``speed_ratio^2 inertia``. The MBS with Lanchester shafts (ratios +2 and -2,
their inertia made large enough to matter) must turn exactly as the MBS without them whose flywheel on crank 1
is heavier by that reduced inertia; and the gear holds ``theta_shaft - ratio theta_crank1`` constant.
"""

import dataclasses

import numpy as np
import pytest

from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import run_mbs
from engines.presets import preset

SHAFT_INERTIA_KGM2 = 0.02  # each of the two shafts: with ratio 2, 0.08 kg m^2 at crank 1 (flywheel 0.3)
OPTIONS = MbsOptions(steps_per_rev=400, settle_cycles=0, cycles=1, error_estimate=False)


def test_geared_balance_shafts_add_ratio_squared_inertia_to_crank_1():
    spec = preset("example-i4-lanchester")
    shafts = tuple(dataclasses.replace(s, inertia_kgm2=SHAFT_INERTIA_KGM2) for s in spec.balancing.balance_shafts)
    assert sorted(s.speed_ratio for s in shafts) == [-2, 2]
    geared = spec.with_changes(balancing=dataclasses.replace(spec.balancing, balance_shafts=shafts))
    reduced = sum(s.speed_ratio**2 * s.inertia_kgm2 for s in shafts)
    lumped = spec.with_changes(balancing=dataclasses.replace(spec.balancing, balance_shafts=()),
                               flywheel=dataclasses.replace(spec.flywheel, inertia_kgm2=spec.flywheel.inertia_kgm2
                                                            + reduced))
    a, b = run_mbs(geared, OPTIONS), run_mbs(lumped, OPTIONS)
    assert a.ok and b.ok, (a.message, b.message)
    span = np.ptp(b.series["omega_rad_s"])
    np.testing.assert_allclose(a.series["omega_rad_s"], b.series["omega_rad_s"], atol=1e-6 * span)
    for ma, mb in zip(a.series["section_moment_nm"], b.series["section_moment_nm"], strict=True):
        np.testing.assert_allclose(ma, mb, atol=1e-4 * np.ptp(mb))  # twists to ~1e-8 rad (k = 6e5 Nm/rad)
    assert a.scalars["cyclic_irregularity"] == pytest.approx(b.scalars["cyclic_irregularity"], rel=1e-5)


def test_gear_holds_the_shaft_angle_to_the_crank():
    from engines.cranktrain_mbs.assembly import build_model
    from engines.mbs import simulate

    spec = preset("example-i4-lanchester")
    model = build_model(spec, spec.omega_rad_s)
    sim = simulate(model.system, 0.01, 1e-5)
    assert sim.success
    crank = sim.coordinate("crank1")
    for i, shaft in enumerate(spec.balancing.balance_shafts, start=1):
        angle = sim.coordinate(f"balance_shaft{i}") - shaft.speed_ratio * crank
        np.testing.assert_allclose(angle, angle[0], atol=1e-10)

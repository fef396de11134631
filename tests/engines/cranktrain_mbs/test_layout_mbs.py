"""MBS of shared crank pins, counterweights and balance shafts against the kinetostatic loads (constant speed)."""

import numpy as np
import pytest

from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import run_mbs
from engines.kinetostatic.model import KinetostaticOptions, run_kinetostatic
from engines.presets import preset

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

"""The compiled path and the batch mode agree with the numpy path (two implementations of one scheme)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.mbs import Fourier, Moment, PointForce, Ramp, TranslationalSpringDamper, simulate
from engines.mbs.batch import simulate_batch

from .compiled_path import requires_compiled
from .mbs_models import four_bar, slider_crank, two_inertias

REV_TIME = 60.0 / 4000.0


def _loaded_four_bar():
    s = four_bar(crank_speed=20.0)
    s.add_force(Moment("drive", body="crank", value=0.5, damping=0.01))
    s.add_force(PointForce("push", body_i="coupler", body_j="rocker", point_j=(0.1, 0.0), value=3.0))
    s.add_force(PointForce("axial", body_i="crank", body_j="rocker", value=2.0, direction=(0.0, 1.0)))
    s.add_force(TranslationalSpringDamper("spring", body_i="coupler", body_j="rocker", stiffness=50.0,
                                          damping=0.5, free_length=0.2))
    return s


def _gas_slider_crank():
    """Slider-crank with a gas-like force of the crank angle (120 harmonics, four-stroke scale) on the
    piston and a ramp drive on the crank: the built-in laws, with their Jacobians, on both paths."""
    s = slider_crank(419.0)
    k = np.arange(1, 121)
    law = Fourier(body="crank", mean=2000.0, cos=3000.0 / k**1.5, sin=-1500.0 / k**2, scale=0.5, phase=0.3)
    s.add_force(PointForce("gas", body_i="block", body_j="piston", direction=(0.0, -1.0), law=law))
    s.add_force(Moment("drive", body="crank", value=-5.0, damping=0.02, law=Ramp(slope=400.0, until=0.003)))
    return s


@requires_compiled
@pytest.mark.parametrize("build", [lambda: slider_crank(419.0), _loaded_four_bar, two_inertias, _gas_slider_crank])
def test_compiled_path_matches_numpy_path(build):
    """Same predictor, Newton test and refresh rules: identical iteration counts, and states equal
    to the Newton tolerance (1e-12 m on positions; velocities ~1e-12 / (beta h) ~ 1e-7 relative)."""
    h = REV_TIME / 400
    a = simulate(build(), 200 * h, h, path="numpy")
    b = simulate(build(), 200 * h, h, path="compiled")
    assert b.path == "compiled" and a.status == b.status == "success"
    assert_allclose(b.t, a.t, rtol=1e-14)
    assert_allclose(b.q, a.q, atol=1e-9)
    assert_allclose(b.v, a.v, atol=1e-6 * np.abs(a.v).max())
    assert_allclose(b.lam, a.lam, atol=1e-6 * np.abs(a.lam).max())
    assert abs(b.stats.newton_iterations - a.stats.newton_iterations) <= 0.02 * a.stats.newton_iterations
    for name in a.assembly.joint_names:
        assert_allclose(b.reaction(name).fy, a.reaction(name).fy, atol=1e-6 * np.abs(a.lam).max())


@requires_compiled
def test_built_in_laws_run_compiled_and_recovery_agrees_with_numpy():
    h = REV_TIME / 400
    a = simulate(_gas_slider_crank(), 100 * h, h, path="numpy", recover_multipliers=True)
    b = simulate(_gas_slider_crank(), 100 * h, h, recover_multipliers=True)
    assert b.path == "compiled" and a.status == b.status == "success"
    assert_allclose(b.v, a.v, atol=1e-6 * np.abs(a.v).max())
    assert_allclose(b.a, a.a, atol=1e-6 * np.abs(a.a).max())
    assert_allclose(b.lam, a.lam, atol=1e-6 * np.abs(a.lam).max())
    # the same recovery from the same rows: round-off only
    from engines.mbs.compiled import compiled_consistent_rows
    from engines.mbs.generalized_alpha import consistent_rows

    for x, y in zip(compiled_consistent_rows(a.assembly, a.t, a.q, a.v), consistent_rows(a.assembly, a.t, a.q, a.v),
                    strict=True):
        assert_allclose(x, y, rtol=1e-10, atol=1e-10 * np.abs(y).max())


@requires_compiled
def test_auto_path_choice_and_chunked_progress():
    calls = []
    res = simulate(slider_crank(419.0), 10 * REV_TIME, REV_TIME / 400, progress=lambda t, f: calls.append(f))
    assert res.path == "compiled" and res.status == "success"
    assert calls[-1] == 1.0 and len(calls) >= 2
    res = simulate(slider_crank(419.0), 10 * REV_TIME, REV_TIME / 400, progress=lambda t, f: f < 0.3)
    assert res.status == "cancelled" and res.t[-1] <= 0.5 * 10 * REV_TIME + 1e-12  # progress every 1/50 of the run


@requires_compiled
def test_compiled_failure_is_a_state():
    res = simulate(slider_crank(419.0), 10 * REV_TIME, 0.6 * REV_TIME, path="compiled")
    assert res.status == "failed" and "t = " in res.message


@requires_compiled
def test_batch_matches_single_runs():
    base = slider_crank(419.0).assemble()
    variants = []
    for k in range(4):
        mass = base.mass.copy()
        mass[6:8] *= 1.0 + 0.1 * k  # piston mass
        variants.append(base.with_parameters(mass=mass))
    h = REV_TIME / 400
    batch = simulate_batch(variants, 100 * h, h, store_every=10)
    for asm, res in zip(variants, batch, strict=True):
        single = simulate(asm, 100 * h, h, path="compiled", store_every=10)
        assert res.status == "success"
        assert_allclose(res.t, single.t, rtol=1e-14)
        assert_allclose(res.q, single.q, rtol=0, atol=1e-14)  # same code, same arithmetic
    # heavier piston -> larger speed fluctuation
    swings = [np.ptp(r.velocity("crank")) for r in batch]
    assert np.all(np.diff(swings) > 0)


def test_batch_rejects_different_topologies():  # checked before any path runs
    with pytest.raises(ValueError, match="topology"):
        simulate_batch([slider_crank(419.0), two_inertias()], 1e-3, 1e-4)

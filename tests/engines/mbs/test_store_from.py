"""``simulate(store_from=, track=)`` (contract rule 4, issue 16): only the rows from ``store_from`` on are kept
(the last always), the tracked coordinates at every step, and every kept number is that of a full run."""

import pytest
from numpy.testing import assert_array_equal

from engines.mbs import simulate
from engines.mbs.batch import simulate_batch
from engines.mbs.integrator import numba_available

from .mbs_models import slider_crank, two_inertias

H = 1e-4
PATHS = ["numpy", "compiled"] if numba_available() else ["numpy"]


def _tail(full, store_from):
    """The rows of ``full`` a run with ``store_from`` keeps."""
    keep = full.t >= store_from - 1e-12
    keep[-1] = True
    return keep


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("store_every", [1, 3])
@pytest.mark.parametrize("chunked", [False, True])
def test_rows_from_store_from_on_equal_those_of_a_full_run(path, store_every, chunked):
    progress = (lambda t, fraction: None) if chunked else None
    steps = 90 if path == "numpy" else 3001
    full = simulate(two_inertias(), steps * H, H, path=path, store_every=store_every, progress=progress)
    part = simulate(two_inertias(), steps * H, H, path=path, store_every=store_every, progress=progress,
                    store_from=0.37 * steps * H, track=(("rotor2", "theta"),))
    keep = _tail(full, 0.37 * steps * H)
    assert part.status == full.status == "success" and part.t[0] > 0.37 * steps * H - H
    for name in ("t", "q", "v", "a", "lam"):
        assert_array_equal(getattr(part, name), getattr(full, name)[keep], err_msg=name)
    assert part.stats == full.stats
    every = simulate(two_inertias(), steps * H, H, path=path, progress=progress)
    assert_array_equal(part.tracked_t, every.t)
    assert_array_equal(part.tracked[:, 0], every.coordinate("rotor2"))


@pytest.mark.parametrize("path", PATHS)
def test_store_from_at_the_extremes(path):
    full = simulate(slider_crank(419.0), 40 * H, H, path=path)
    before = simulate(slider_crank(419.0), 40 * H, H, path=path, store_from=-1.0)
    after = simulate(slider_crank(419.0), 40 * H, H, path=path, store_from=1.0)
    assert_array_equal(before.q, full.q)
    assert_array_equal(after.t, full.t[-1:]) and assert_array_equal(after.q, full.q[-1:])
    assert before.tracked is None


def test_batch_keeps_the_same_rows():
    systems = [two_inertias(), two_inertias(stiffness=3e5)]
    batch = simulate_batch(systems, 300 * H, H, store_from=150 * H)
    for system, result in zip(systems, batch, strict=True):
        single = simulate(system, 300 * H, H, store_from=150 * H)
        assert_array_equal(result.t, single.t)
        assert_array_equal(result.q, single.q)
        assert result.t[0] == pytest.approx(150 * H) and len(result.t) == 151


def test_misuse_is_a_value_error():
    with pytest.raises(ValueError, match="track"):
        simulate(two_inertias(), 10 * H, H, track=(("nobody", "theta"),))
    with pytest.raises(ValueError, match="store_from"):
        simulate(two_inertias(), 10 * H, H, store_from=float("nan"))

"""The steady run stores only what it reports (issue 16): rows from the last settle cycle on, the cycle mean
speeds from the crank angle tracked at every step; its results equal those of a run that stores every row."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.core.units import revolution_s
from engines.cranktrain_mbs import steady
from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import RUN_MARGIN, run_mbs, store_from_s
from engines.presets import preset

TIMINGS = ("solve_wall_s", "error_estimate_wall_s", "stored_rows")


def assert_same(a, b, path="result"):
    """Equal to 1e-12 of each quantity's amplitude (lists, arrays and dicts recursively)."""
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for key in a:
            if key not in TIMINGS:
                assert_same(a[key], b[key], f"{path}.{key}")
    elif isinstance(a, str | bool | type(None)) or (isinstance(a, list) and a and isinstance(a[0], str)):
        assert a == b, path
    elif isinstance(a, list | tuple) and a and isinstance(a[0], dict | list | np.ndarray):
        assert len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{path}[{k}]")
    else:
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        scale = np.abs(y).max() if y.size else 0.0
        assert_allclose(x, y, rtol=0.0, atol=1e-12 * max(scale, 1e-300), err_msg=path)


@pytest.fixture(scope="module")
def twelve_settle_cycles():
    spec = preset("thesis-4cyl-gas")
    options = MbsOptions(steps_per_rev=200, settle_cycles=12, cycles=1, error_estimate=False)
    return spec, options, run_mbs(spec, options)


def test_a_twelve_settle_cycle_run_stores_the_reported_cycle_and_the_last_settle_cycle(twelve_settle_cycles):
    spec, options, result = twelve_settle_cycles
    assert result.ok
    step = revolution_s(spec.speed_rpm) / 200
    per_cycle = 200 * round(spec.cycle_deg / 360.0)  # 400 steps per working cycle
    t_end = options.total_cycles * spec.cycle_deg / 360.0 * revolution_s(spec.speed_rpm) * (1 + RUN_MARGIN) + 4 * step
    steps = math.ceil(t_end / step * (1 - 1e-12))
    first = math.ceil(store_from_s(spec, options.settle_cycles) / step * (1 - 1e-12))
    assert result.scalars["steps"] == steps  # one attempt: the shaft neither lagged nor ran ahead
    # rows from the start of the last settle cycle to the end: the reported cycle, the kept one, the run margin
    assert result.scalars["stored_rows"] == steps - first + 1
    assert result.scalars["stored_rows"] <= 2 * per_cycle * (1 + 0.1)
    assert result.scalars["stored_rows"] < (options.total_cycles * per_cycle) / 6  # not 13 cycles
    assert len(result.scalars["cycle_mean_speeds_rpm"]) == options.total_cycles  # every cycle still reported


def test_the_results_equal_those_of_a_run_that_stores_every_row(twelve_settle_cycles, monkeypatch):
    spec, options, result = twelve_settle_cycles
    monkeypatch.setattr(steady, "store_from_s", lambda spec, settle: 0.0)
    everything = run_mbs(spec, options)
    assert everything.scalars["stored_rows"] == everything.scalars["steps"] + 1
    assert everything.scalars["load_iterations"] == result.scalars["load_iterations"]
    assert_same(result.scalars, everything.scalars, "scalars")
    assert_same(result.series, everything.series, "series")
    assert_same(result.cylinders, everything.cylinders, "cylinders")
    assert result.warnings == everything.warnings


def test_a_shaft_that_runs_ahead_of_the_stored_rows_is_run_again_storing_every_row(monkeypatch):
    """Stored rows that begin after the reported cycles (a shaft faster than the nominal speed): the run is
    repeated with every row, and the result is the same."""
    spec = preset("thesis-2cyl-gas")
    options = MbsOptions(steps_per_rev=100, settle_cycles=2, cycles=1, error_estimate=False)
    reference = run_mbs(spec, options)
    monkeypatch.setattr(steady, "store_from_s", lambda spec, settle: 2.5 * 2 * revolution_s(spec.speed_rpm))
    again = run_mbs(spec, options)
    assert again.scalars["stored_rows"] == again.scalars["steps"] + 1
    assert_same(again.scalars, reference.scalars, "scalars")
    assert_same(again.series, reference.series, "series")

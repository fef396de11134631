"""Tests of the parameter sweep: grids, metrics, executors (process pool, Dask, serial), failures, cancellation."""

import csv
import io
import os
from pathlib import Path

import pytest

from backend.export import result_csv
from engines.description.cranktrain import to_dict
from engines.description.errors import SpecError
from engines.models import run_model
from engines.presets import preset
from engines.studies.grid import expand_values, grid_points, set_path
from engines.studies.sweep import SweepOptions, run_point, run_sweep

INERTIAS = [0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 2.0]  # kg m^2, eight flywheels
SPEEDS = [2000.0, 4000.0]  # rpm
ROOT = Path(__file__).resolve().parents[3]  # the repository, where the package ``tests`` lives
CRASH_SPEED_RPM = 3100.0  # a point at this speed kills its worker (see crashing_point)


def crashing_point(task: dict) -> dict:
    """A point function that kills the worker process for one point and runs the others normally."""
    if task["spec"]["speed_rpm"] == CRASH_SPEED_RPM:
        os._exit(3)
    return run_point(task)


def failing_point(task: dict) -> dict:
    """A point function that raises for one point (a model bug)."""
    if task["spec"]["speed_rpm"] == CRASH_SPEED_RPM:
        raise RuntimeError("model exploded")
    return run_point(task)


@pytest.fixture(scope="module")
def base():
    return preset("thesis-2cyl-gas")


def inertia_speed_options(**extra) -> SweepOptions:
    return SweepOptions(model="analytic", metrics=["cyclic_irregularity"],
                        parameters={"flywheel.inertia_kgm2": INERTIAS, "speed_rpm": SPEEDS}, **extra)


def irregularity(result) -> dict:
    return {(r["flywheel.inertia_kgm2"], r["speed_rpm"]): r["cyclic_irregularity"] for r in result.scalars["rows"]}


def check_monotonic(table: dict) -> None:
    for speed in SPEEDS:
        values = [table[(j, speed)] for j in INERTIAS]
        assert all(a > b for a, b in zip(values, values[1:], strict=False)), values
    for j in INERTIAS:
        assert table[(j, SPEEDS[0])] > table[(j, SPEEDS[1])]


def test_values_ranges_and_grid():
    assert expand_values("x", [1, 2]) == [1, 2]
    assert expand_values("x", {"from": 0.1, "to": 0.5, "step": 0.1}) == [0.1, 0.2, 0.3, 0.4, 0.5]
    assert expand_values("x", {"start": 0, "stop": 1, "num": 3}) == [0.0, 0.5, 1.0]
    with pytest.raises(SpecError, match="options.parameters.x"):
        expand_values("x", {"from": 1, "to": 0, "step": 1})
    with pytest.raises(SpecError):
        expand_values("x", "1, 2")
    points = grid_points({"a": [1, 2], "b": [10, 20, 30]})
    assert len(points) == 6 and points[0] == {"a": 1, "b": 10} and points[1] == {"a": 1, "b": 20}


def test_set_path(base):
    data = to_dict(base)
    set_path(data, "cylinders[1].firing_deg", 540.0)
    set_path(data, "flywheel.stiffness_nm_per_rad", 1e5)  # optional field left out of the JSON form
    assert data["flywheel"]["stiffness_nm_per_rad"] == 1e5
    with pytest.raises(SpecError, match="does not exist"):
        set_path(data, "flywheel.nothing.deeper", 1)
    with pytest.raises(SpecError, match="index"):
        set_path(data, "cylinders[7].firing_deg", 1)


def test_options_are_checked():
    with pytest.raises(SpecError, match="model"):
        SweepOptions(model="sweep", parameters={"speed_rpm": [1000]})
    with pytest.raises(SpecError, match="parameters"):
        SweepOptions(model="analytic")
    with pytest.raises(SpecError, match="differences"):
        SweepOptions(model="analytic", metrics=["differences"], parameters={"speed_rpm": [1000]})
    with pytest.raises(SpecError, match="options.model"):
        run_model("sweep", preset("thesis-2cyl-gas"), {"model": "nope", "parameters": {"speed_rpm": [1]}})


def test_inertia_speed_grid_on_the_process_pool_and_on_dask(base, monkeypatch):
    """8 flywheels x 2 speeds: 16 rows, irregularity falling with inertia and speed; Dask gives the same numbers."""
    monkeypatch.delenv("CRANKSIM_DASK_SCHEDULER", raising=False)
    pooled = run_model("sweep", base, {"model": "analytic", "metrics": ["cyclic_irregularity", "torque_amplitude"],
                                       "parameters": {"flywheel.inertia_kgm2": INERTIAS, "speed_rpm": SPEEDS},
                                       "workers": 2})
    assert pooled.ok, pooled.message
    assert pooled.scalars["executor"] == "process" and pooled.scalars["succeeded"] == 16
    assert len(pooled.scalars["rows"]) == 16
    check_monotonic(irregularity(pooled))

    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        monkeypatch.setenv("CRANKSIM_DASK_SCHEDULER", cluster.scheduler_address)
        on_dask = run_sweep(base, SweepOptions(**{**pooled_options(), "workers": None}))
    assert on_dask.ok and on_dask.scalars["executor"] == "dask"
    assert irregularity(on_dask) == irregularity(pooled)  # identical numbers, not just close


def pooled_options() -> dict:
    return {"model": "analytic", "metrics": ["cyclic_irregularity", "torque_amplitude"],
            "parameters": {"flywheel.inertia_kgm2": INERTIAS, "speed_rpm": SPEEDS}}


def test_rows_export_as_csv(base):
    result = run_sweep(base, SweepOptions(model="kinetostatic", metrics=["free_force_amplitude", "torque_mean_nm"],
                                          parameters={"speed_rpm": [1000, 2000, 3000]}, executor="serial"))
    table = list(csv.DictReader(io.StringIO(result_csv(result.to_dict()))))
    assert len(table) == 3 and table[0]["status"] == "succeeded"
    assert {"speed_rpm", "free_force_vertical_amplitude_n", "torque_mean_nm", "message"} <= set(table[0])
    # mass forces only: the vertical free force amplitude grows with the square of the speed
    amplitude = [float(r["free_force_vertical_amplitude_n"]) for r in table]
    assert amplitude[1] / amplitude[0] == pytest.approx(4.0, rel=1e-9)
    assert result.series["speed_rpm"] == [1000.0, 2000.0, 3000.0]


def test_failing_points_do_not_stop_the_sweep(base):
    """A bad value (SpecError), a model that fails and a model that raises: each its row, the rest runs."""
    options = SweepOptions(model="analytic", metrics=["cyclic_irregularity"], executor="serial",
                           points=[{"speed_rpm": 3000.0}, {"flywheel.inertia_kgm2": -1.0},
                                   {"speed_rpm": 40.0, "flywheel.inertia_kgm2": 0.0},
                                   {"speed_rpm": CRASH_SPEED_RPM}, {"speed_rpm": 4000.0}])
    result = run_sweep(base, options, point_function=failing_point)
    rows = result.scalars["rows"]
    assert [r["status"] for r in rows] == ["succeeded", "failed", "failed", "failed", "succeeded"]
    assert "flywheel.inertia_kgm2" in rows[1]["message"]
    assert rows[2]["message"] and rows[2]["cyclic_irregularity"] is None
    assert "model exploded" in rows[3]["message"]
    assert result.ok and result.scalars["failed"] == 3 and "3 of 5" in result.message
    assert result_csv(result.to_dict()).count("\n") == 6


def test_a_killed_worker_does_not_kill_the_sweep(base, monkeypatch):
    """os._exit in the worker for one point: the pool is recreated, the others are re-run and succeed."""
    monkeypatch.syspath_prepend(str(ROOT))  # spawned workers unpickle crashing_point from this module
    speeds = [2000.0, 2500.0, CRASH_SPEED_RPM, 3500.0, 4000.0]
    options = SweepOptions(model="kinetostatic", metrics=["torque_mean_nm"], parameters={"speed_rpm": speeds},
                           executor="process", workers=2)
    result = run_sweep(base, options, point_function=crashing_point)
    status = {r["speed_rpm"]: r["status"] for r in result.scalars["rows"]}
    assert status == {s: ("failed" if s == CRASH_SPEED_RPM else "succeeded") for s in speeds}
    crashed = next(r for r in result.scalars["rows"] if r["speed_rpm"] == CRASH_SPEED_RPM)
    assert "died" in crashed["message"]
    assert result.ok and any("worker died" in w for w in result.warnings)


def test_cancel_stops_pending_points(base):
    calls = []

    def progress(fraction, message):
        calls.append(fraction)
        return len(calls) < 3

    options = SweepOptions(model="kinetostatic", metrics=["torque_mean_nm"], executor="serial",
                           parameters={"speed_rpm": {"from": 1000, "to": 5000, "step": 500}})
    result = run_sweep(base, options, progress)
    assert result.status == "cancelled"
    statuses = [r["status"] for r in result.scalars["rows"]]
    assert statuses.count("cancelled") >= 5 and statuses[0] == "succeeded"
    assert result.scalars["cancelled"] == statuses.count("cancelled")


def test_compare_differences_metric(base):
    """The Table-14 differences per point of a compare sweep (short MBS runs)."""
    options = SweepOptions(model="compare", metrics=["differences", "cyclic_irregularity",
                                                     "section_moment_amplitudes"],
                           model_options={"steps_per_rev": 100, "settle_cycles": 0}, executor="serial",
                           parameters={"flywheel.inertia_kgm2": [1.0]})
    row = run_sweep(base, options).scalars["rows"][0]
    assert row["status"] == "succeeded", row["message"]
    assert 0 <= row["free_force_vertical_n_relative_difference"] < 0.2
    assert row["section_moment_amplitude_nm_1"] > 100  # from the MBS scalars of compare
    assert 0 < row["cyclic_irregularity"] < 0.02

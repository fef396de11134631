"""The sweep's executors across real process boundaries: a pool that dies with its parent, a pool forked from a
warm process, and a Dask cluster of worker processes (LocalCluster, processes=True)."""

import subprocess
import sys
import time
from pathlib import Path

import pytest

from backend.jobs.lifeline import alive
from engines.presets import preset
from engines.studies import executors
from engines.studies.sweep import SweepOptions, run_sweep

ROOT = Path(__file__).resolve().parents[3]
SPEEDS = [1500.0, 2000.0, 3000.0, 4000.0]  # rpm, four analytic points
DIE_WAIT_S = 5.0  # Longest wait for a pool process to end after its parent was killed.


def analytic_options(**extra) -> SweepOptions:
    return SweepOptions(model="analytic", metrics=["cyclic_irregularity"], parameters={"speed_rpm": SPEEDS}, **extra)


def irregularity(result) -> list[float]:
    return [r["cyclic_irregularity"] for r in result.scalars["rows"]]


@pytest.fixture(scope="module")
def serial():
    result = run_sweep(preset("thesis-2cyl-gas"), analytic_options(executor="serial"))
    assert result.ok and result.scalars["succeeded"] == len(SPEEDS)
    return irregularity(result)


POOL_SCRIPT = """
import sys, time
from engines.studies.executors import PoolExecutor
pool = PoolExecutor(2)
futures = [pool.submit(time.sleep, 60) for _ in range(2)]
time.sleep(0.5)
while len(pool._pool._processes) < 2:
    time.sleep(0.05)
print(" ".join(str(p) for p in pool._pool._processes), flush=True)
time.sleep(60)
"""


@pytest.mark.parametrize("method", ["spawn", "fork"])
def test_pool_processes_die_with_their_parent(method):
    """SIGKILL of the process that owns the pool (a job worker, the CLI): its pool processes end too."""
    script = f"from engines.studies.executors import configure_pool; configure_pool({method!r})\n" + POOL_SCRIPT
    parent = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    try:
        children = [int(p) for p in parent.stdout.readline().split()]
        assert len(children) == 2 and all(alive(p) for p in children)
    finally:
        parent.kill()
        parent.wait(10)
    deadline = time.monotonic() + DIE_WAIT_S
    while any(alive(p) for p in children) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(alive(p) for p in children), "pool processes outlived their parent"


def test_forked_pool_gives_the_serial_numbers(serial, monkeypatch):
    monkeypatch.setitem(executors._pool_settings, "start_method", "fork")
    result = run_sweep(preset("thesis-2cyl-gas"), analytic_options(executor="process", workers=2))
    assert result.ok and result.scalars["executor"] == "process" and result.scalars["workers"] == 2
    assert irregularity(result) == serial


def test_sweep_on_a_dask_cluster_of_processes(serial, monkeypatch):
    """Two Dask worker processes behind a scheduler on a TCP port: points and results cross process boundaries.
    Preloaded with ``engines.studies.executors`` (as compose.yaml's workers), each has imported the engines and
    loaded the kernels numba's cache holds before its first point."""
    distributed = pytest.importorskip("dask.distributed")

    def worker_state() -> tuple:  # nested: pickled by value, the workers cannot import this test module
        import os
        import sys

        imported = "engines.models" in sys.modules  # before the import below
        from engines.cranktrain_mbs.warmup import is_warm, kernels_cached

        return os.getpid(), imported, is_warm(), kernels_cached()

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  protocol="tcp", host="127.0.0.1", preload=["engines.studies.executors"]) as cluster:
        monkeypatch.setenv(executors.DASK_ENV, cluster.scheduler_address)
        with distributed.Client(cluster) as client:
            states = list(client.run(worker_state).values())
        result = run_sweep(preset("thesis-2cyl-gas"), analytic_options())
        reports = []

        def progress(fraction, message):  # one report per finished point; stop after the first point
            reports.append(fraction)
            return len(reports) < 2

        many = SweepOptions(model="analytic", metrics=["cyclic_irregularity"],
                            parameters={"speed_rpm": [1000.0 + 100 * k for k in range(40)]})
        stopped = run_sweep(preset("thesis-2cyl-gas"), many, progress)
    statuses = [row["status"] for row in stopped.scalars["rows"]]
    assert stopped.status == "cancelled" and stopped.scalars["executor"] == "dask"
    assert reports[0] == 0.0 and 0 < reports[1] < 1 and statuses.count("cancelled") >= 30  # at most 2 x 2 in flight
    assert statuses.count("succeeded") >= 1 and set(statuses) == {"succeeded", "cancelled"}
    pids = {state[0] for state in states}
    assert len(pids) == 2 and not pids & {__import__("os").getpid()}
    assert all(imported and warm == cached for _, imported, warm, cached in states), states
    assert result.ok and result.scalars["executor"] == "dask" and result.scalars["workers"] == 2
    assert irregularity(result) == serial


HEAP_SCRIPT = """
import resource, numpy as np
from engines.studies.executors import heap_as_glibc_grows_it

def faults():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(50):
        np.ones(2**17)  # 1 MiB, allocated, touched and freed
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

faults()
print(faults(), heap_as_glibc_grows_it(), faults())
"""


def test_the_dask_workers_allocator_reuses_the_heap():
    """Under a Dask nanny's MALLOC_TRIM_THRESHOLD_=65536 every 1 MiB array is a fresh mapping (256 page faults
    each); after heap_as_glibc_grows_it() (the workers' preload) it comes from the heap again."""
    env = {**__import__("os").environ, "MALLOC_TRIM_THRESHOLD_": "65536"}
    out = subprocess.run([sys.executable, "-c", HEAP_SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=60)
    before, applied, after = out.stdout.split()
    assert applied == "True", out.stderr
    assert int(before) > 50 * 200 and int(after) < 50 * 10, out.stdout

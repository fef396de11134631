"""Workers that hold everything a job needs, against a real ``cranksim serve``: the server's own code (never the
working directory's), the numba kernels (loaded by the forkserver, or compiled in the background on a cold cache
with the job saying so), and sweeps that fan out over a process pool inside the job and stop with it."""

import os
import time
from pathlib import Path

import httpx
import pytest

from backend.jobs.lifeline import alive
from engines.cranktrain_mbs.warmup import COMPILING_MESSAGE, kernels_cached
from engines.description.cranktrain import to_dict
from engines.mbs.integrator import numba_available
from engines.presets import preset
from tests.backend.server import Server

FINAL = ("succeeded", "failed", "cancelled")
LOADED_S = 0.05  # A worker that found the kernels loaded spends microseconds on them; loading takes >= 0.1 s.
TINY_MBS = {"steps_per_rev": 50, "settle_cycles": 0, "cycles": 1}  # The quickest MBS job.
SLOW_MBS = {"steps_per_rev": 400, "settle_cycles": 0, "cycles": 300}  # Seconds per point: cancelled mid-point.
DIE_WAIT_S = 5.0  # Longest wait for a cancelled sweep's pool processes to end.


@pytest.fixture(scope="module")
def spec():
    return to_dict(preset("thesis-2cyl-gas"))


def wait(client: httpx.Client, job_id: str, timeout: float = 120.0, seen: list | None = None) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = client.get(f"/api/jobs/{job_id}").json()
        if seen is not None:
            seen.append(job["message"])
        if job["status"] in FINAL:
            return job
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} did not finish within {timeout} s")


def submit(client: httpx.Client, model: str, spec: dict, options: dict | None = None) -> str:
    r = client.post("/api/jobs", json={"model": model, "spec": spec, "options": options or {}})
    assert r.status_code == 202, r.text
    return r.json()["id"]


def children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(entry.name))
    return out


def test_workers_run_the_servers_code_not_the_working_directory(tmp_path, spec):
    """A directory holding packages named like ours, as the working directory: jobs still run the server's code
    (Python's forkserver would put the working directory first on its path)."""
    for name in ("engines", "backend"):
        (tmp_path / "cwd" / name).mkdir(parents=True)
        (tmp_path / "cwd" / name / "__init__.py").write_text("raise ImportError('imported from the working directory')")
    with Server(tmp_path / "data", cwd=tmp_path / "cwd") as server, httpx.Client(base_url=server.url) as client:
        job = wait(client, submit(client, "kinetostatic", spec))
    assert job["status"] == "succeeded", job["message"]


@pytest.mark.skipif(not numba_available(), reason="numba is not installed or CRANKSIM_NUMBA=0")
def test_a_warm_servers_mbs_job_finds_the_kernels_loaded(tmp_path, spec):
    if not kernels_cached():
        pytest.skip("numba's cache is cold here (run `cranksim warm`)")
    with Server(tmp_path / "data") as server, httpx.Client(base_url=server.url) as client:
        wait(client, submit(client, "kinetostatic", spec))  # the forkserver is up and warm
        job = wait(client, submit(client, "mbs", spec, TINY_MBS))
    assert job["status"] == "succeeded", job["message"]
    assert job["timings"]["kernels_s"] < LOADED_S, job["timings"]


@pytest.mark.slow
@pytest.mark.skipif(not numba_available(), reason="numba is not installed or CRANKSIM_NUMBA=0")
def test_a_cold_cache_compiles_in_the_background_and_the_job_says_so(tmp_path, spec):
    """Empty NUMBA_CACHE_DIR: the server starts at once, other jobs run meanwhile, the MBS job reports the
    compilation in its message; once compiled, the next MBS job finds the kernels loaded."""
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}
    with Server(tmp_path / "data", env=env) as server, httpx.Client(base_url=server.url) as client:
        mbs = submit(client, "mbs", spec, TINY_MBS)
        quick = wait(client, submit(client, "kinetostatic", spec))
        messages = []
        job = wait(client, mbs, timeout=300, seen=messages)
        assert quick["status"] == "succeeded" and job["status"] == "succeeded", job["message"]
        assert quick["finished_at"] < job["finished_at"]
        assert any(m.startswith(COMPILING_MESSAGE) for m in messages), set(messages)
        wait(client, submit(client, "kinetostatic", dict(spec, name="refill the spares")))
        later = wait(client, submit(client, "mbs", dict(spec, name="later"), TINY_MBS))
    assert later["status"] == "succeeded" and later["timings"]["kernels_s"] < LOADED_S, later["timings"]


def test_an_api_sweep_runs_on_a_process_pool(tmp_path, spec):
    options = {"model": "analytic", "metrics": ["cyclic_irregularity"], "workers": 2,
               "parameters": {"speed_rpm": [1500, 2000, 3000, 4000]}}
    with Server(tmp_path / "data") as server, httpx.Client(base_url=server.url) as client:
        job_id = submit(client, "sweep", spec, options)
        assert wait(client, job_id)["status"] == "succeeded"
        result = client.get(f"/api/jobs/{job_id}/result").json()
    assert result["scalars"]["executor"] == "process" and result["scalars"]["workers"] == 2
    assert result["scalars"]["succeeded"] == 4 and not result["warnings"]


def test_cancelling_an_api_sweep_ends_its_pool(tmp_path, spec):
    """Slow points on a pool of two: cancelled, the job stops and its pool processes end, none left running."""
    options = {"model": "mbs", "model_options": SLOW_MBS, "metrics": ["cyclic_irregularity"], "workers": 2,
               "parameters": {"speed_rpm": [2000, 3000, 4000, 5000, 6000, 7000]}}
    with Server(tmp_path / "data") as server, httpx.Client(base_url=server.url) as client:
        job_id = submit(client, "sweep", spec, options)
        deadline = time.monotonic() + 30
        pool = []
        while len(pool) < 2 and time.monotonic() < deadline:
            job = client.get(f"/api/jobs/{job_id}").json()
            pool = children(job["worker_pid"]) if job.get("worker_pid") else []
            time.sleep(0.05)
        assert len(pool) >= 2, "the sweep did not start a pool of two"
        assert client.delete(f"/api/jobs/{job_id}").status_code in (200, 202)
        assert wait(client, job_id)["status"] == "cancelled"
        deadline = time.monotonic() + DIE_WAIT_S
        while any(alive(p) for p in pool) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(alive(p) for p in pool), "pool processes outlived the cancelled sweep"
    assert os.getpid() not in pool


def test_with_a_dask_scheduler_the_forkserver_holds_dask_distributed():
    """The forkserver's preload imports dask.distributed when CRANKSIM_DASK_SCHEDULER is set (a sweep's job would
    import it each time, 0.4-0.6 s), and not otherwise."""
    import subprocess
    import sys

    pytest.importorskip("dask.distributed")
    script = "import sys, backend.jobs.preload; print('distributed' in sys.modules)"
    root = Path(__file__).resolve().parents[2]
    env = {k: v for k, v in os.environ.items() if k != "CRANKSIM_DASK_SCHEDULER"}
    for address, expected in (("tcp://127.0.0.1:1", "True"), (None, "False")):
        run_env = dict(env, CRANKSIM_DASK_SCHEDULER=address) if address else env
        out = subprocess.run([sys.executable, "-c", script], cwd=root, env=run_env, capture_output=True, text=True,
                             timeout=120)
        assert out.stdout.strip() == expected, out.stderr[-2000:]

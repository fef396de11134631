"""REST API overhead against a real ``cranksim serve`` on loopback: 50 concurrent kinetostatic jobs.

Checks that all jobs complete and none is lost, and prints the API overhead per job, "submit to
running" (goal below 20 ms):

- idle: jobs submitted one at a time to an idle pool; overhead = the moment the job's worker
  process reports it runs (``started_at + timings.start_s``) minus the moment the client sent the
  POST (same clock: loopback, one machine). Split into the POST round trip, the dispatcher's
  pick-up and the worker process start.
- concurrent: 50 jobs posted at once; POST latency, and per job the dispatcher pick-up (claim
  minus the later of its creation and the last time a worker slot freed) plus the process start.

- submit to result (issue 17), idle warm server (between jobs the bench waits IDLE_S, so the spares are forked
  and warm and the store's log is checkpointed, and it prints the machine's load): from the POST to the last
  byte of the result, as two clients see it: one that waits for the end (``GET /api/jobs/{id}/result?wait=30``,
  answered when the job finishes) and one that polls the status every 2 ms and then fetches the result;
  ``kinetostatic`` of thesis-4cyl-gas (goal below 50 ms) and ``mbs`` of thesis-2cyl-gas (goal: within 100 ms of
  the same solve in this process, measured in the same run). The goals are judged on the waiting client.
- sweep through the API (issue 17): 16 MBS steady states of thesis-2cyl-gas (flywheel 0.5 .. 2 kg m^2) on a pool
  of 2 processes inside the job, against the same sweep run serially in this process (goal: 1.7x the
  throughput); then the same sweep through a server whose CRANKSIM_DASK_SCHEDULER names a LocalCluster of 2
  worker processes (one thread each), preloaded as compose.yaml's workers are (``engines.studies.executors``:
  the engines imported and the kernels loaded when a worker starts), and the per-point time on each executor.
  After each serial run, the cores the machine leaves free (two processes forked from this one solving at once):
  each repeat's speed-up is printed next to them (the speed-up over the free cores is the pool's efficiency).

- first MBS job as after ``make run`` on a fresh clone (issue 17, goal below 5 s): ``cranksim warm`` into an empty
  numba cache (the compilation ``make run`` does once; timed apart), a server started on it, an MBS job of
  thesis-2cyl-gas submitted as soon as it answers: submit to result.

- with ``--baseline-tree DIR`` (the source tree of another commit: ``git archive <commit> | tar -x -C DIR``): the
  kinetostatic submit to result on that tree's server and on this one's, alternately in one run (both with
  CRANKSIM_NUMBA=0: the model does not use the kernels, and the older tree's cache would compile in the
  background meanwhile); the older server is asked by polling every 2 ms, this one also by waiting.

Run: ``python -m bench.bench_api [--jobs 50] [--workers N] [--no-sweep | --only latency|sweep|first]
[--baseline-tree DIR]`` (from the repository root).
"""

import argparse
import asyncio
import os
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import httpx
import numpy as np

from engines.description.cranktrain import to_dict
from engines.models import run_model
from engines.presets import preset
from engines.studies.sweep import SweepOptions, run_sweep
from tests.backend.server import Server, cranksim_command

TARGET_MS = 20.0  # Issue 7: API overhead per job, submit to running.
IDLE_JOBS = 20  # Jobs of the idle measurement.
FINAL = ("succeeded", "failed", "cancelled")
LATENCY_JOBS = 15  # Jobs of each submit-to-result measurement.
RESULT_POLL_S = 0.002  # Status poll period of the polling submit-to-result client.
RESULT_WAIT_S = 30  # ``wait`` of the waiting client's result request.
IDLE_S = 0.3  # Pause before each submit-to-result job: the server's spares refilled and warm, its log checkpointed.
KINETOSTATIC_TARGET_MS = 50.0  # Issue 17: kinetostatic submit to result, idle warm server.
MBS_EXTRA_TARGET_MS = 100.0  # Issue 17: mbs submit to result minus the same solve in this process.
FIRST_MBS_TARGET_S = 5.0  # Issue 17: make run on a fresh clone, then the first MBS job, submit to result.
SWEEP_POINTS = 16  # Issue 17: MBS steady states of the API sweep.
SWEEP_WORKERS = 2  # Processes of the API sweep's pool and workers of the Dask cluster.
SWEEP_TARGET_RATIO = 1.7  # Issue 17: API sweep throughput over the serial sweep in one process.
SWEEP_REPEATS = 3  # Serial and API sweeps run alternately this often; the best of each counts (shared cores).
DASK_PRELOAD = "engines.studies.executors"  # Preload module of the Dask workers (as in compose.yaml).


def ts(text: str | None) -> float | None:
    return None if text is None else datetime.fromisoformat(text).timestamp()


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def summary(name: str, values_s: list[float]) -> str:
    ms = [v * 1e3 for v in values_s]
    return (f"{name:<34} median {statistics.median(ms):7.2f} ms   p95 {pct(ms, 0.95):7.2f} ms"
            f"   max {max(ms):7.2f} ms")


def wait_all(client: httpx.Client, ids: list[str], timeout: float = 300.0) -> list[dict]:
    deadline = time.monotonic() + timeout
    pending, done = set(ids), {}
    while pending:
        for job_id in list(pending):
            job = client.get(f"/api/jobs/{job_id}").json()
            if job["status"] in FINAL:
                done[job_id] = job
                pending.discard(job_id)
        if time.monotonic() > deadline:
            raise SystemExit(f"{len(pending)} jobs did not finish within {timeout} s")
        time.sleep(0.05)
    return [done[j] for j in ids]


def idle_overhead(client: httpx.Client, spec: dict) -> dict[str, list[float]]:
    out = {"total": [], "post": [], "pickup": [], "process": []}
    for k in range(IDLE_JOBS):
        body = {"model": "kinetostatic", "spec": dict(spec, name=f"idle {k} {time.time()}")}
        sent = time.time()
        r = client.post("/api/jobs", json=body)
        answered = time.time()
        job = wait_all(client, [r.json()["id"]])[0]
        started, created = ts(job["started_at"]), ts(job["created_at"])
        running = started + job["timings"]["start_s"]
        out["total"].append(running - sent)
        out["post"].append(answered - sent)
        out["pickup"].append(started - created)
        out["process"].append(job["timings"]["start_s"])
    return out


async def post_all(url: str, bodies: list[dict]) -> list[tuple[str, float]]:
    limits = httpx.Limits(max_connections=len(bodies))
    async with httpx.AsyncClient(base_url=url, timeout=60, limits=limits) as client:
        async def one(body):
            t0 = time.perf_counter()
            r = await client.post("/api/jobs", json=body)
            r.raise_for_status()
            return r.json()["id"], time.perf_counter() - t0

        return await asyncio.gather(*(one(b) for b in bodies))


def concurrent(client: httpx.Client, url: str, spec: dict, n: int) -> None:
    before = client.get("/api/jobs", params={"limit": 1}).json()["count"]
    bodies = [{"model": "kinetostatic", "spec": dict(spec, name=f"concurrent {k} {time.time()}")} for k in range(n)]
    t0 = time.perf_counter()
    posted = asyncio.run(post_all(url, bodies))
    t_posted = time.perf_counter() - t0
    ids = [job_id for job_id, _ in posted]
    jobs = wait_all(client, ids)
    wall = time.perf_counter() - t0
    after = client.get("/api/jobs", params={"limit": 1}).json()["count"]
    statuses = {s: sum(j["status"] == s for j in jobs) for s in FINAL}
    lost = n - len(set(ids))
    print(f"\n{n} concurrent submissions: all posted in {t_posted * 1e3:.0f} ms, all finished in {wall:.2f} s")
    print(f"  statuses {statuses}; distinct ids {len(set(ids))}; jobs in the store {before} -> {after}")
    assert statuses["succeeded"] == n and lost == 0 and after - before == n, "jobs lost or failed"
    print("  " + summary("POST latency (under load)", [dt for _, dt in posted]))
    print(f"  server time per submission (posting wall / jobs): {t_posted / n * 1e3:.2f} ms")
    finished = sorted(ts(j["finished_at"]) for j in jobs)
    pickup = []
    for j in jobs:
        started, created = ts(j["started_at"]), ts(j["created_at"])
        freed = max([f for f in finished if f <= started] + [created])
        pickup.append(started - freed)
    print("  " + summary("dispatcher pick-up", pickup))
    print("  " + summary("worker process start", [j["timings"]["start_s"] for j in jobs]))
    overhead = [p + j["timings"]["start_s"] + dt for p, j, (_, dt) in zip(pickup, jobs, posted, strict=True)]
    print("  " + summary("overhead (POST + pick-up + start)", overhead))
    run = [j["timings"]["run_s"] + j["timings"].get("encode_s", 0.0) for j in jobs]
    print("  " + summary("model run + result encoding", run))


def submit_to_result(client: httpx.Client, body: dict, poll: bool = False) -> tuple[float, dict]:
    """Seconds from the POST to the last byte of the result, and the finished job; ``poll``: the client polls the
    status every RESULT_POLL_S, else it asks for the result with ``wait`` (answered when the job ends)."""
    started = time.perf_counter()
    job_id = client.post("/api/jobs", json=body).json()["id"]
    if poll:
        while client.get(f"/api/jobs/{job_id}").json()["status"] not in FINAL:
            time.sleep(RESULT_POLL_S)
        response = client.get(f"/api/jobs/{job_id}/result")
    else:
        while (response := client.get(f"/api/jobs/{job_id}/result", params={"wait": RESULT_WAIT_S})).status_code \
                == 409 and client.get(f"/api/jobs/{job_id}").json()["status"] not in FINAL:
            pass  # still running after RESULT_WAIT_S (a long sweep): ask again
    response.raise_for_status()
    elapsed = time.perf_counter() - started
    return elapsed, client.get(f"/api/jobs/{job_id}").json()


def latency(client: httpx.Client, model: str, spec: dict, options: dict | None = None,
            count: int = LATENCY_JOBS) -> tuple[dict[str, list[float]], dict]:
    """Submit-to-result seconds of ``count`` jobs per client (``wait``, ``poll``, alternately), the last job."""
    out, job = {"wait": [], "poll": []}, {}
    for k in range(count):
        for client_kind in out:
            body = {"model": model, "spec": dict(spec, name=f"latency {client_kind} {k} {time.time()}"),
                    "options": options or {}}
            time.sleep(IDLE_S)  # an idle server: spares refilled and warm, the store's log checkpointed
            elapsed, job = submit_to_result(client, body, poll=client_kind == "poll")
            assert job["status"] == "succeeded", job["message"]
            out[client_kind].append(elapsed)
    return out, job


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def in_process(model: str, spec, count: int = 5) -> list[float]:
    run_model(model, spec)  # warm-up
    out = []
    for _ in range(count):
        started = time.perf_counter()
        run_model(model, spec)
        out.append(time.perf_counter() - started)
    return out


def submit_to_result_section(client: httpx.Client) -> None:
    spec4, spec2 = preset("thesis-4cyl-gas"), preset("thesis-2cyl-gas")
    print(f"\nsubmit to result, idle warm server ({IDLE_S:g} s idle before each job; {load()}):")
    kin, job = latency(client, "kinetostatic", to_dict(spec4))
    kin_ms = statistics.median(kin["wait"]) * 1e3
    print("  " + summary("kinetostatic thesis-4cyl-gas, waiting", kin["wait"]))
    print("  " + summary(f"  polling every {RESULT_POLL_S * 1e3:g} ms", kin["poll"]))
    print(f"    job timings (last): { {k: round(v * 1e3, 1) for k, v in job['timings'].items()} } ms")
    verdict = "meets" if kin_ms < KINETOSTATIC_TARGET_MS else "MISSES"
    print(f"    median (waiting client) {verdict} the {KINETOSTATIC_TARGET_MS:g} ms goal; {load()}")
    solve, mbs = [], {"wait": [], "poll": []}
    for _ in range(3):  # alternately, so that both see the same load of the machine
        solve += in_process("mbs", spec2, count=3)
        for kind, values in latency(client, "mbs", to_dict(spec2), count=3)[0].items():
            mbs[kind] += values
    extra_ms = (statistics.median(mbs["wait"]) - statistics.median(solve)) * 1e3
    print("  " + summary("mbs thesis-2cyl-gas, waiting", mbs["wait"]))
    print("  " + summary(f"  polling every {RESULT_POLL_S * 1e3:g} ms", mbs["poll"]))
    print("  " + summary("  the same solve in this process", solve))
    print(f"    median submit to result (waiting client) minus median solve: {extra_ms:.1f} ms"
          f" ({'meets' if extra_ms < MBS_EXTRA_TARGET_MS else 'MISSES'} the {MBS_EXTRA_TARGET_MS:g} ms goal);"
          f" polling client: {(statistics.median(mbs['poll']) - statistics.median(solve)) * 1e3:.1f} ms; {load()}")


def first_mbs_section(data_dir: Path) -> None:
    """``cranksim warm`` into an empty numba cache, a server started on it, its first MBS job at once."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(data_dir / "numba-cache")}
    started = time.perf_counter()
    warm = subprocess.run([*cranksim_command(), "warm"], env=env, capture_output=True, text=True, timeout=600)
    warm_s = time.perf_counter() - started
    print(f"\nfirst MBS job after make run on a fresh clone (empty numba cache; {load()}):")
    print(f"  cranksim warm: {warm_s:.1f} s ({warm.stdout.strip() or warm.stderr.strip()[-200:]})")
    started = time.perf_counter()
    with Server(data_dir / "first", workers=2, env={"NUMBA_CACHE_DIR": env["NUMBA_CACHE_DIR"]}) as server, \
            httpx.Client(base_url=server.url, timeout=60) as client:
        up_s = time.perf_counter() - started
        elapsed, job = submit_to_result(client, {"model": "mbs", "spec": to_dict(preset("thesis-2cyl-gas"))})
    assert job["status"] == "succeeded", job["message"]
    timings = {k: round(v, 3) for k, v in job["timings"].items()}
    print(f"  server answering after {up_s:.2f} s; first MBS job submit to result {elapsed:.2f} s"
          f" ({'meets' if elapsed < FIRST_MBS_TARGET_S else 'MISSES'} the {FIRST_MBS_TARGET_S:g} s goal), timings"
          f" {timings} s")


def baseline_section(tree: Path, data_dir: Path, count: int = LATENCY_JOBS) -> None:
    """Kinetostatic submit to result on the server of source tree ``tree`` and on this one's, alternately."""
    here = Path(__file__).resolve().parents[1]
    spec = to_dict(preset("thesis-4cyl-gas"))
    command = [sys.executable, "-m", "backend.cli"]
    env = {"CRANKSIM_NUMBA": "0", "PYTHONSAFEPATH": "1"}
    with Server(data_dir / "baseline", command=command, cwd=tree, env={**env, "PYTHONPATH": str(tree)}) as old, \
            Server(data_dir / "current", command=command, cwd=here, env={**env, "PYTHONPATH": str(here)}) as new, \
            httpx.Client(base_url=old.url, timeout=30) as old_client, \
            httpx.Client(base_url=new.url, timeout=30) as new_client:
        clients = {f"{tree.name}, polling": (old_client, True), "this tree, polling": (new_client, True),
                   "this tree, waiting": (new_client, False)}
        times = {name: [] for name in clients}
        print(f"\nkinetostatic submit to result, the server of {tree} and this one alternately ({load()}):")
        for k in range(count + 1):
            for name, (client, poll) in clients.items():
                body = {"model": "kinetostatic", "spec": dict(spec, name=f"baseline {k} {time.time()}")}
                time.sleep(IDLE_S)
                elapsed, job = submit_to_result(client, body, poll=poll)
                assert job["status"] == "succeeded", job["message"]
                if k:  # the first round starts the servers' forkservers and spares
                    times[name].append(elapsed)
        for name, values in times.items():
            print("  " + summary(name, values))
        print(f"  {load()}")


def _solve(_=None) -> float:
    started = time.perf_counter()
    run_model("mbs", preset("thesis-2cyl-gas"))
    return time.perf_counter() - started


def cores_pool():
    """Two processes forked from this one (before it starts any thread), warm, for :func:`free_cores`."""
    import concurrent.futures as cf
    import multiprocessing

    pool = cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("fork"))
    list(pool.map(_solve, range(2)))  # started and warm
    return pool


def free_cores(pool, solves: int = 4) -> float:
    """Cores this run gets: the 2 processes of ``pool`` solving ``solves`` times each, work (a solve alone, timed
    just before: the best of 2) over wall time."""
    single_s = min(pool.submit(_solve).result() for _ in range(2))
    started = time.perf_counter()
    list(pool.map(_solve, range(2 * solves)))
    return 2 * solves * single_s / (time.perf_counter() - started)


def sweep_options() -> dict:
    inertias = [float(f"{j:.6g}") for j in np.linspace(0.5, 2.0, SWEEP_POINTS)]
    return {"model": "mbs", "metrics": ["cyclic_irregularity", "section_moment_amplitudes"],
            "parameters": {"flywheel.inertia_kgm2": inertias}, "workers": SWEEP_WORKERS}


def api_sweep(client: httpx.Client, name: str) -> tuple[float, dict]:
    body = {"model": "sweep", "spec": dict(to_dict(preset("thesis-2cyl-gas")), name=name), "options": sweep_options()}
    elapsed, job = submit_to_result(client, body)
    assert job["status"] == "succeeded", job["message"]
    scalars = client.get(f"/api/jobs/{job['id']}/result").json()["scalars"]
    assert scalars["succeeded"] == SWEEP_POINTS, scalars["rows"][0]["message"]
    return elapsed, scalars


def point_ms(scalars: dict) -> float:
    """Median time of one point in its process (rows' wall_s), ms."""
    return statistics.median(row["wall_s"] for row in scalars["rows"]) * 1e3


def sweep_runs(client: httpx.Client, spec, dask_client: httpx.Client | None, pool) -> dict[str, list]:
    """(seconds, median point ms) of each run: serial in this process, API on the pool, API on Dask, alternately."""
    runs = {"serial": [], "pool": [], "dask": [], "cores": []}
    for k in range(SWEEP_REPEATS):  # alternately, so that all see the same load of the machine
        started = time.perf_counter()
        serial = run_sweep(spec, SweepOptions(**{**sweep_options(), "executor": "serial"}))
        runs["serial"].append((time.perf_counter() - started, point_ms(serial.scalars)))
        assert serial.scalars["succeeded"] == SWEEP_POINTS
        runs["cores"].append(free_cores(pool))
        api_s, scalars = api_sweep(client, f"sweep {k} {time.time()}")
        assert scalars["executor"] == "process", scalars["executor"]
        runs["pool"].append((api_s, point_ms(scalars)))
        if dask_client is not None:
            dask_s, scalars = api_sweep(dask_client, f"dask {k} {time.time()}")
            assert scalars["executor"] == "dask", scalars["executor"]
            runs["dask"].append((dask_s, point_ms(scalars)))
    return runs


def sweep_section(client: httpx.Client, data_dir: Path) -> None:
    spec = preset("thesis-2cyl-gas")
    run_model("mbs", spec)  # warm-up of this process
    print(f"\nsweep of {SWEEP_POINTS} MBS steady states, thesis-2cyl-gas (submit to result; best of {SWEEP_REPEATS},"
          f" run alternately; {load()}):")
    pool = cores_pool()
    try:
        from dask.distributed import LocalCluster
    except ImportError:
        print("  Dask: skipped (dask.distributed is not installed)")
        runs = sweep_runs(client, spec, None, pool)
    else:
        with LocalCluster(n_workers=SWEEP_WORKERS, threads_per_worker=1, processes=True, dashboard_address=None,
                          preload=[DASK_PRELOAD]) as cl, \
                Server(data_dir / "dask", workers=2, env={"CRANKSIM_DASK_SCHEDULER": cl.scheduler_address}) as server, \
                httpx.Client(base_url=server.url, timeout=60) as dask_client:
            api_sweep(dask_client, f"dask warm-up {time.time()}")  # the Dask server's forkserver and spares started
            runs = sweep_runs(client, spec, dask_client, pool)
    pool.shutdown()
    serial_s = min(t for t, _ in runs["serial"])
    cores = runs.pop("cores")
    labels = {"serial": "serial, this process", "pool": f"API, pool of {SWEEP_WORKERS} in the job",
              "dask": f"API, Dask LocalCluster of {SWEEP_WORKERS} processes"}
    for kind, values in runs.items():
        if not values:
            continue
        if kind != "serial":  # per repeat: the speed-up over that repeat's serial run and over the cores it had
            pairs = [(s_ / t_, c_) for (s_, _), (t_, _), c_ in zip(runs["serial"], values, cores, strict=True)]
            per_run = ", ".join(f"{r:.2f}x with {c:.2f} cores free ({r / min(c, SWEEP_WORKERS):.0%})"
                                for r, c in pairs)
        best = min(t for t, _ in values)
        line = (f"  {labels[kind]:<38}: {best:6.2f} s = {60.0 * SWEEP_POINTS / best:6.1f} points/min (runs"
                f" {', '.join(f'{t:.2f}' for t, _ in values)} s; a point {', '.join(f'{p:.0f}' for _, p in values)}"
                f" ms in its process)")
        if kind != "serial":
            ratio = serial_s / best
            line += f": {ratio:.2f}x the serial throughput"
            if kind == "pool":
                line += f" ({'meets' if ratio >= SWEEP_TARGET_RATIO else 'MISSES'} the {SWEEP_TARGET_RATIO:g}x goal)"
        print(line)
        if kind != "serial":
            print(f"    per repeat: {per_run}")
    print(f"  cores free (2 processes forked from this one solving at once, after each serial run):"
          f" {', '.join(f'{c:.2f}' for c in cores)} of 2; {load()}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=50)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-sweep", action="store_true", help="skip the sweep section")
    parser.add_argument("--only", choices=("latency", "sweep", "first"), help="run only that section")
    parser.add_argument("--baseline-tree", type=Path, help="also: kinetostatic submit to result against the server"
                        " of this source tree (another commit's), alternately")
    args = parser.parse_args()
    spec = to_dict(preset("thesis-4cyl-gas"))
    with tempfile.TemporaryDirectory() as tmp, Server(Path(tmp) / "data", workers=args.workers) as server:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            wait_all(client, [client.post("/api/jobs", json={"model": "kinetostatic", "spec": spec}).json()["id"]])
            if args.baseline_tree and args.only in (None, "latency"):
                baseline_section(args.baseline_tree.resolve(), Path(tmp))
            if args.only == "sweep":
                sweep_section(client, Path(tmp))
                return
            if args.only == "latency":
                submit_to_result_section(client)
                return
            if args.only == "first":
                first_mbs_section(Path(tmp))
                return
            idle = idle_overhead(client, spec)
            print(f"cranksim serve on {server.url}, {args.workers} workers, kinetostatic thesis-4cyl-gas")
            print(f"\nidle pool, {IDLE_JOBS} jobs one at a time (submit -> worker running):")
            print("  " + summary("overhead (submit to running)", idle["total"]))
            print("  " + summary("  POST round trip", idle["post"]))
            print("  " + summary("  dispatcher pick-up", idle["pickup"]))
            print("  " + summary("  worker process start", idle["process"]))
            verdict = "meets" if statistics.median(idle["total"]) * 1e3 < TARGET_MS else "MISSES"
            print(f"  median {verdict} the {TARGET_MS:g} ms goal")
            submit_to_result_section(client)
            if not args.no_sweep:
                sweep_section(client, Path(tmp))
            concurrent(client, server.url, spec, args.jobs)
            first_mbs_section(Path(tmp))


if __name__ == "__main__":
    main()

"""REST API overhead against a real ``cranksim serve`` on loopback: 50 concurrent kinetostatic jobs.

Checks that all jobs complete and none is lost, and prints the API overhead per job, "submit to
running" (goal below 20 ms):

- idle: jobs submitted one at a time to an idle pool; overhead = the moment the job's worker
  process reports it runs (``started_at + timings.start_s``) minus the moment the client sent the
  POST (same clock: loopback, one machine). Split into the POST round trip, the dispatcher's
  pick-up and the worker process start.
- concurrent: 50 jobs posted at once; POST latency, and per job the dispatcher pick-up (claim
  minus the later of its creation and the last time a worker slot freed) plus the process start.

Run: ``python -m bench.bench_api [--jobs 50] [--workers N]`` (from the repository root).
"""

import argparse
import asyncio
import os
import statistics
import tempfile
import time
from datetime import datetime
from pathlib import Path

import httpx

from engines.description.cranktrain import to_dict
from engines.presets import preset
from tests.backend.server import Server

TARGET_MS = 20.0  # Issue 7: API overhead per job, submit to running.
IDLE_JOBS = 20  # Jobs of the idle measurement.
FINAL = ("succeeded", "failed", "cancelled")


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=50)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    spec = to_dict(preset("thesis-4cyl-gas"))
    with tempfile.TemporaryDirectory() as tmp, Server(Path(tmp) / "data", workers=args.workers) as server:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            wait_all(client, [client.post("/api/jobs", json={"model": "kinetostatic", "spec": spec}).json()["id"]])
            idle = idle_overhead(client, spec)
            print(f"cranksim serve on {server.url}, {args.workers} workers, kinetostatic thesis-4cyl-gas")
            print(f"\nidle pool, {IDLE_JOBS} jobs one at a time (submit -> worker running):")
            print("  " + summary("overhead (submit to running)", idle["total"]))
            print("  " + summary("  POST round trip", idle["post"]))
            print("  " + summary("  dispatcher pick-up", idle["pickup"]))
            print("  " + summary("  worker process start", idle["process"]))
            verdict = "meets" if statistics.median(idle["total"]) * 1e3 < TARGET_MS else "MISSES"
            print(f"  median {verdict} the {TARGET_MS:g} ms goal")
            concurrent(client, server.url, spec, args.jobs)


if __name__ == "__main__":
    main()

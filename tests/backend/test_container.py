"""The image as a user runs it: built from the repository, started fresh, its first MBS job timed.

Needs a container engine (``docker`` or ``podman`` whose ``info`` answers) and the base image or a registry to
pull it from; skipped with the reason otherwise. Marked slow (the build takes minutes).
"""

import shutil
import subprocess
import time
import uuid
from pathlib import Path

import httpx
import pytest

from engines.description.cranktrain import to_dict
from engines.presets import preset
from tests.backend.server import free_port

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
ENGINES = ("docker", "podman")  # Container engines tried, in this order.
BUILD_TIMEOUT_S = 1200  # Longest image build.
START_TIMEOUT_S = 60  # Longest wait for the container's /api/health.
FIRST_MBS_S = 2.0  # Issue 17: a fresh container's first MBS job, submit to result.
PULL_FAILURES = ("pull access denied", "failed to resolve", "dial tcp", "no such host", "i/o timeout",
                 "connection refused", "temporary failure in name resolution", "error pinging docker registry",
                 "manifest unknown", "failed to do request")  # A build that could not fetch its base image.


def container_engine() -> tuple[str | None, str]:
    """The first engine whose ``info`` answers, or None and why none does."""
    reasons = []
    for name in ENGINES:
        path = shutil.which(name)
        if path is None:
            reasons.append(f"{name}: not installed")
            continue
        try:
            out = subprocess.run([path, "info"], capture_output=True, text=True, timeout=30)
        except (OSError, subprocess.TimeoutExpired) as err:
            reasons.append(f"{name}: {err}")
            continue
        if out.returncode == 0:
            return path, ""
        reasons.append(f"{name}: `{name} info` failed: {(out.stderr or out.stdout).strip().splitlines()[-1:]}")
    return None, "; ".join(reasons)


@pytest.fixture(scope="module")
def image():
    engine, why = container_engine()
    if engine is None:
        pytest.skip(f"no container engine to build and run the image ({why})")
    tag = f"cranksim-test:{uuid.uuid4().hex[:8]}"
    out = subprocess.run([engine, "build", "-t", tag, str(ROOT)], capture_output=True, text=True,
                         timeout=BUILD_TIMEOUT_S)
    if out.returncode != 0:
        log = (out.stderr + out.stdout).lower()
        if any(f in log for f in PULL_FAILURES):
            pytest.skip(f"the image build could not fetch its base image: {out.stderr.strip().splitlines()[-1:]}")
        pytest.fail(f"image build failed:\n{out.stderr[-4000:]}")
    yield engine, tag
    subprocess.run([engine, "rmi", "-f", tag], capture_output=True, timeout=120)


def test_a_fresh_containers_first_mbs_job_takes_no_compilation(image):
    engine, tag = image
    port = free_port()
    name = f"cranksim-test-{uuid.uuid4().hex[:8]}"
    subprocess.run([engine, "run", "-d", "--rm", "--name", name, "-p", f"127.0.0.1:{port}:8000",
                    "-e", "CRANKSIM_WORKERS=2", tag], check=True, capture_output=True, timeout=120)
    try:
        url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + START_TIMEOUT_S
        while True:
            try:
                if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            assert time.monotonic() < deadline, "the container did not answer /api/health"
            time.sleep(0.2)
        with httpx.Client(base_url=url, timeout=30) as client:
            started = time.perf_counter()
            job_id = client.post("/api/jobs", json={"model": "mbs", "spec": to_dict(preset("thesis-2cyl-gas"))}
                                 ).json()["id"]
            while (job := client.get(f"/api/jobs/{job_id}").json())["status"] not in ("succeeded", "failed"):
                assert time.perf_counter() - started < 120, job
                time.sleep(0.02)
            client.get(f"/api/jobs/{job_id}/result").raise_for_status()
            elapsed = time.perf_counter() - started
        assert job["status"] == "succeeded", job["message"]
        print(f"fresh container, first MBS job: {elapsed:.2f} s, timings {job['timings']}")
        assert elapsed < FIRST_MBS_S, (elapsed, job["timings"])
        user = subprocess.run([engine, "exec", name, "id", "-u"], capture_output=True, text=True, timeout=30)
        assert user.stdout.strip() == "10001"
    finally:
        subprocess.run([engine, "rm", "-f", name], capture_output=True, timeout=60)

"""What can be checked of the image without a container engine: the Dockerfile's directives, its
health-check command, the entrypoint command, and that the package builds from the repository."""

import ast
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.backend.server import cranksim_command

ROOT = Path(__file__).resolve().parents[2]


def directives() -> list[tuple[str, str]]:
    text = (ROOT / "Dockerfile").read_text().replace("\\\n", " ")
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            word, _, rest = line.partition(" ")
            out.append((word.upper(), rest.strip()))
    return out


def values(name: str) -> list[str]:
    return [rest for word, rest in directives() if word == name]


def test_dockerfile_directives():
    assert values("FROM") == ["python:3.11-slim"]
    user = values("USER")
    assert user and user[-1] not in ("root", "0")
    assert any("constraints.txt" in run and "pip install" in run for run in values("RUN"))
    assert json.loads(values("VOLUME")[0]) == ["/data"]
    assert values("EXPOSE") == ["8000"]
    env = " ".join(values("ENV"))
    assert "CRANKSIM_DATA_DIR=/data" in env
    assert "CRANKSIM_FRONTEND_DIR" not in env  # the page is package data of the install, not a path in /app
    assert json.loads(values("CMD")[-1]) == ["cranksim", "serve", "--host", "0.0.0.0", "--port", "8000"]


def test_healthcheck_is_valid_python_on_the_health_route():
    check = values("HEALTHCHECK")[0]
    command = json.loads(check[check.index("CMD") + 3:].strip())
    assert command[:2] == ["python", "-c"]
    ast.parse(command[2])
    assert "/api/health" in command[2] and "urllib" in command[2]


def test_dockerignore_keeps_local_state_out():
    ignored = (ROOT / ".dockerignore").read_text().split()
    assert {".venv", ".git", "data"} <= set(ignored)


def test_entrypoint_command_runs():
    out = subprocess.run(cranksim_command() + ["serve", "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for option in ("--host", "--port", "--workers"):
        assert option in out.stdout


@pytest.mark.slow
def test_package_builds_from_the_repository(tmp_path):
    """The image's install step (a non-editable install from the repo): the wheel holds the packages, the gas data
    and the design page with its pinned Plotly.js and palette (tests/backend/test_install.py serves it)."""
    out = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
                         capture_output=True, text=True, timeout=180)
    if out.returncode != 0 and ("No matching distribution" in out.stderr or "Could not find" in out.stderr):
        pytest.skip(f"no package index for the build backend: {out.stderr.strip().splitlines()[-1]}")
    assert out.returncode == 0, out.stderr
    names = zipfile.ZipFile(next(tmp_path.glob("cranksim-*.whl"))).namelist()
    assert "backend/main.py" in names and "backend/jobs/worker.py" in names
    assert "engines/gas/data/default_gas_pressure.csv" in names
    for name in ("frontend/__init__.py", "frontend/index.html", "frontend/css/app.css", "frontend/js/main.js",
                 "frontend/js/palette.json", "frontend/vendor/plotly-3.7.0.min.js"):
        assert name in names, name

"""numba is optional: ``CRANKSIM_NUMBA=0`` (or numba missing) leaves the numpy solver, complete."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from engines.mbs import simulate
from engines.mbs.integrator import choose_path, numba_available

from .compiled_path import requires_compiled
from .mbs_models import slider_crank

REV_TIME = 60.0 / 4000.0
ROOT = Path(__file__).resolve().parents[3]

SCRIPT = """
import json, sys
from engines.mbs import simulate, simulate_batch
from tests.engines.mbs.mbs_models import slider_crank
h = 60.0 / 4000.0 / 400
auto = simulate(slider_crank(419.0), 20 * h, h, recover_multipliers=True)
fy = float(auto.reaction("bearing").fy[-1])
try:
    simulate(slider_crank(419.0), 20 * h, h, path="compiled")
    refused = ""
except ValueError as exc:
    refused = str(exc)
batch = simulate_batch([slider_crank(419.0), slider_crank(420.0)], 20 * h, h)
print(json.dumps({"path": auto.path, "note": auto.path_note, "status": auto.status, "refused": refused,
                  "batch": [r.status for r in batch], "batch_path": [r.path for r in batch],
                  "numba_imported": any(m == "numba" or m.startswith("numba.") for m in sys.modules)}))
"""


def test_switch_off_runs_numpy_refuses_compiled_and_never_imports_numba():
    env = dict(os.environ, CRANKSIM_NUMBA="0")
    out = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                         check=True, timeout=300)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["path"] == "numpy" and got["status"] == "success"
    assert "CRANKSIM_NUMBA=0" in got["note"] and "CRANKSIM_NUMBA=0" in got["refused"]
    assert "path='compiled' cannot run" in got["refused"]
    assert got["batch"] == ["success", "success"] and got["batch_path"] == ["numpy", "numpy"]
    assert not got["numba_imported"]


def test_switch_is_read_at_every_path_choice(monkeypatch):
    asm = slider_crank(419.0).assemble()
    monkeypatch.setenv("CRANKSIM_NUMBA", "0")
    assert not numba_available()
    assert choose_path(asm, "auto", False) == ("numpy", "numba is switched off (CRANKSIM_NUMBA=0)")
    with pytest.raises(ValueError, match="CRANKSIM_NUMBA=0"):
        simulate(asm, 10 * REV_TIME / 400, REV_TIME / 400, path="compiled")
    monkeypatch.setenv("CRANKSIM_NUMBA", "1")
    assert choose_path(asm, "numpy", False) == ("numpy", "requested")


@requires_compiled
def test_switch_on_chooses_the_compiled_path(monkeypatch):
    monkeypatch.delenv("CRANKSIM_NUMBA", raising=False)
    assert choose_path(slider_crank(419.0).assemble(), "auto", False)[0] == "compiled"

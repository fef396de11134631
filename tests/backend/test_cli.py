"""The command line: presets, run, formats, and one-line errors with exit code 2 for bad input."""

import json
import re
import subprocess
import sys

import pytest

from backend.cli import main, parse_option
from engines.presets import PRESETS


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "backend.cli", *args], capture_output=True, text=True, timeout=120)


def test_presets_lists_every_name(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name in PRESETS:
        assert name in out


def test_preset_prints_a_description_that_runs(tmp_path, capsys):
    assert main(["preset", "thesis-2cyl-gas"]) == 0
    spec = json.loads(capsys.readouterr().out)
    assert spec["cylinders"][1]["firing_deg"] == 540
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec))
    out = tmp_path / "result.json"
    assert main(["run", str(path), "--model", "kinetostatic", "-o", "step_deg=1", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["model"] == "kinetostatic" and result["status"] == "succeeded"
    assert len(result["series"]["shaft_deg"]) == 720
    assert {"free_force_vertical_n", "free_force_horizontal_n", "torque_nm"} <= set(result["series"])
    assert len(result["series"]["cylinders"]) == 2
    assert "free_force_vertical_max_n" in result["scalars"] and "torque_mean_nm" in result["scalars"]


def test_csv_format(tmp_path, capsys):
    main(["preset", "thesis-1cyl-nogas"])
    path = tmp_path / "spec.json"
    path.write_text(capsys.readouterr().out)
    assert main(["run", str(path), "--format", "csv", "-o", "step_deg=2"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    header = lines[0].split(",")
    assert header[0] == "shaft_deg" and "cyl1_piston_travel_m" in header
    assert len(lines) == 1 + 360


def test_run_on_a_terminal_prints_a_summary_and_json_when_piped_or_asked(tmp_path, capsys, monkeypatch):
    main(["preset", "thesis-2cyl-gas"])
    path = tmp_path / "spec.json"
    path.write_text(capsys.readouterr().out)
    assert main(["run", str(path)]) == 0  # stdout not a terminal (captured, as when piped): the JSON contract
    assert json.loads(capsys.readouterr().out)["model"] == "kinetostatic"
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    assert main(["run", str(path)]) == 0
    summary = capsys.readouterr().out
    assert summary.startswith("kinetostatic: succeeded\n") and len(summary) < 5000
    assert re.search(r"^torque_mean_nm +[-\d.e+]+$", summary, re.MULTILINE) and "--out FILE" in summary
    assert main(["run", str(path), "--format", "json"]) == 0  # asked for: the full JSON on the terminal too
    assert len(json.loads(capsys.readouterr().out)["series"]["torque_nm"]) == 1440
    out = tmp_path / "result.json"
    assert main(["run", str(path), "--out", str(out)]) == 0 and capsys.readouterr().out == ""
    assert json.loads(out.read_text())["status"] == "succeeded"


@pytest.mark.parametrize(
    ("mutate", "needle"),
    [
        (lambda d: d["geometry"].update(rod_length_m=0.01), "geometry.rod_length_m"),
        (lambda d: d.update(speed_rpm=-1), "speed_rpm"),
        (lambda d: d["cylinders"][0].update(firing_deg=123), "cylinders[0].firing_deg"),
    ],
)
def test_invalid_description_exits_2_with_one_line_naming_the_field(tmp_path, mutate, needle):
    spec = json.loads(run_cli("preset", "thesis-2cyl-gas").stdout)
    mutate(spec)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(spec))
    proc = run_cli("run", str(path))
    assert proc.returncode == 2
    assert needle in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr


def test_bad_option_file_and_model_exit_2(tmp_path, capsys):
    main(["preset", "thesis-1cyl-nogas"])
    path = tmp_path / "spec.json"
    path.write_text(capsys.readouterr().out)
    assert main(["run", str(path), "-o", "steps=3"]) == 2
    assert "options.steps" in capsys.readouterr().err
    assert main(["run", str(path), "-o", "step_deg=0.7"]) == 2
    assert main(["run", str(tmp_path / "missing.json")]) == 2
    assert main(["run", str(path), "--model", "nonsense"]) == 2
    (tmp_path / "broken.json").write_text("{not json")
    assert main(["run", str(tmp_path / "broken.json")]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_option_values_parse_as_json_where_they_parse():
    assert parse_option("steps_per_rev=400") == ("steps_per_rev", 400)
    assert parse_option("frahme=false") == ("frahme", False)
    assert parse_option("static_moments=include") == ("static_moments", "include")


def test_every_command_has_help():
    for args in (["--help"], ["run", "--help"], ["presets", "--help"], ["preset", "--help"], ["serve", "--help"]):
        proc = run_cli(*args)
        assert proc.returncode == 0 and "usage" in proc.stdout


def test_warnings_go_to_stderr_with_the_result_on_stdout(tmp_path, capsys):
    """An MBS run with a step too coarse for the four-cylinder shaft: the JSON on stdout keeps the warnings, stderr
    shows each one on its own line."""
    assert main(["preset", "thesis-4cyl-gas"]) == 0
    path = tmp_path / "spec.json"
    path.write_text(capsys.readouterr().out)
    assert main(["run", str(path), "--model", "mbs", "-o", "steps_per_rev=100", "-o", "settle_cycles=0",
                 "-o", "error_estimate=false", "--format", "json"]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result["warnings"] and "torsional mode 3" in result["warnings"][0]
    lines = [line for line in captured.err.splitlines() if line.startswith("cranksim: warning: ")]
    assert lines == [f"cranksim: warning: {w}" for w in result["warnings"]]

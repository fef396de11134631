"""Tests of the thesis studies: the quick mode of `cranksim study thesis` regenerates the Table-14 summary."""

import csv
import json

import pytest

from backend.cli import main
from engines.studies.sweep import SweepOptions
from engines.studies.thesis import (
    MASS_FORCE_CHECKS,
    SWEEP_PRESETS,
    TABLE14_CASES,
    case_spec,
    cause_letters,
    free_vibration_period,
    mass_force_checks,
)


def test_mass_force_values_match_the_thesis_appendix():
    """180.43 N, 5132.19 N (1 cyl), 83.27 N, 2368.71 N (2 cyl, Numerical Results 9 and 12) to the printed digits."""
    checks = mass_force_checks()
    assert [c["thesis_n"] for c in checks] == [c["thesis_n"] for c in MASS_FORCE_CHECKS]
    for check in checks:
        assert round(check["ours_n"], 2) == check["thesis_n"], check


def test_cases_and_presets_are_valid():
    assert [case_spec(*c).n_cylinders for c in TABLE14_CASES] == [1, 1, 1, 1, 2, 2, 2, 2, 4]
    for name, factory in SWEEP_PRESETS.items():
        base, options = factory()
        assert SweepOptions(**options).point_list(), name


def test_cause_letters():
    row = {"free_force_full_rel": 0.3, "free_force_stiff_rel": 0.28, "free_force_constant_rel": 0.0}
    assert cause_letters(row, "free_force") == "C"
    row = {"free_force_full_rel": 0.3, "free_force_stiff_rel": 0.01, "free_force_constant_rel": 0.0}
    assert cause_letters(row, "free_force") == "T"
    row = {"free_force_full_rel": 0.2, "free_force_stiff_rel": 0.1, "free_force_constant_rel": 0.0}
    assert cause_letters(row, "free_force") == "C T"
    assert cause_letters({"free_force_full_rel": 0.01}, "free_force") == ""


def test_period_error_grows_as_the_step_coarsens():
    """Figure 51: generalized-alpha's period error of the free torsional vibration falls with finer steps."""
    coarse, fine = free_vibration_period(180), free_vibration_period(800)
    assert 0.01 < coarse["period_error"] < 0.08  # thesis: about 5 % at 180 steps/rev
    assert 0 < fine["period_error"] < 0.01
    assert coarse["exact_period_ms"] == pytest.approx(1e3 / 1303.36, rel=1e-5)  # MODEL.md check value
    # the estimator against generalized-alpha's closed form (issue 13: 11.65 % at 100 steps/rev, decay below 1)
    for run in (free_vibration_period(100), coarse, free_vibration_period(400), fine, free_vibration_period(1600)):
        assert run["period_error"] == pytest.approx(run["theory_period_error"], rel=1e-6)
        assert run["amplitude_ratio_per_period"] == pytest.approx(run["theory_amplitude_ratio_per_period"], abs=1e-9)
        assert run["amplitude_ratio_per_period"] < 1.0
    assert free_vibration_period(100)["period_error"] == pytest.approx(0.11652, abs=5e-5)


def test_cli_study_thesis_quick(tmp_path, capsys):
    code = main(["study", "thesis", "--quick", "--out", str(tmp_path), "--workers", "2"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    text = captured.out
    for value in ("180.43", "5132.19", "83.27", "2368.71"):
        assert value in text
    assert "gas curve is the shipped default" in text and "quick mode" in text
    study = json.loads((tmp_path / "study.json").read_text())
    assert all(c["match"] for c in study["mass_force_checks"])
    assert [r["status"] for r in study["table14_cases"]] == ["succeeded"] * len(TABLE14_CASES)
    table = list(csv.DictReader((tmp_path / "table14.csv").open()))
    cells = {(r["case"], r["quantity"]) for r in table}
    assert len({case for case, _ in cells}) == len(TABLE14_CASES)
    assert ("2 cyl, 4000 rpm, J_F 1", "section_moment[1]") in cells
    assert ("2 cyl, 4000 rpm, J_F 1", "natural_frequency") in cells
    # big flywheel, low speed: a clear free-force difference from the constant speed (thesis: 9 % C, 9 % C)
    for case in ("1 cyl, 750 rpm, J_F 1", "2 cyl, 750 rpm, J_F 1"):
        row = next(r for r in table if r["case"] == case and r["quantity"] == "free_force")
        assert 0.05 < float(row["relative_difference"]) < 0.2 and row["letters"] == "C"
    # no flywheel at 4000 rpm, the thesis' 26.67 %: the kinetostatic value there is the mass-force 2368.71 N
    row = next(r for r in table if r["case"] == "2 cyl, 4000 rpm, J_F 0" and r["quantity"] == "free_force")
    assert float(row["kinetostatic_value"]) == pytest.approx(2368.71, abs=0.005)
    irregularity = study["irregularity"]["2cyl_analytic"]
    at_750 = [r["cyclic_irregularity"] for r in irregularity if r["speed_rpm"] == 750.0 and r["status"] == "succeeded"]
    assert all(a > b for a, b in zip(at_750, at_750[1:], strict=False))

"""Tests of the HTML report: self-contained, thesis-appendix structure, every result kind renders."""

import json
import re

import pytest

from backend.cli import main
from backend.report import model_styles, plotly_js, render_report
from engines.models import run_model
from engines.presets import preset

SHORT_MBS = {"steps_per_rev": 100, "settle_cycles": 0, "harmonics": 40}  # keep the MBS run short


@pytest.fixture(scope="module")
def compare_result():
    return run_model("compare", preset("thesis-2cyl-gas"), SHORT_MBS).to_dict()


def test_compare_report_is_self_contained_and_in_appendix_structure(compare_result):
    page = render_report(compare_result, settings=SHORT_MBS)
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    assert plotly_js()[:2000] in page  # Plotly.js inline ...
    own = page.replace(plotly_js(), "")
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", own) and "http" not in own  # nothing fetched
    for text in ("values of biggest difference: MBS", "amplitude MBS", "rel. difference", "Vertical free force",
                 "Torsional deformation moment, crankshaft section 1", "Numerical Result 1", "cranksim 0",
                 "Solver settings", "steps_per_rev", "description JSON", "two-cylinder with gas"):
        assert text in page, text
    assert page.count("Plotly.newPlot(") >= 3
    styles = model_styles()  # the page's palette (frontend/js/palette.json), not colours of its own
    for model in ("mbs", "kinetostatic"):
        assert json.dumps({"color": styles[model]["color"], "dash": styles[model]["dash"],
                           "width": styles[model]["width"]}) in page
    assert "kinetostatic speed constant by definition" in page  # not a percentage of a constant
    free_force = next(d for d in compare_result["scalars"]["differences"] if d["quantity"] == "free_force_vertical_n")
    assert f"{free_force['mbs_amplitude']:.2f}" in page


def test_other_results_render(compare_result):
    failed = {**compare_result, "status": "failed", "message": "mbs: <boom>"}
    assert "mbs: &lt;boom&gt;" in render_report(failed)
    sweep = run_model("sweep", preset("thesis-2cyl-gas"), {
        "model": "kinetostatic", "metrics": ["free_force_amplitude"], "executor": "serial",
        "parameters": {"speed_rpm": [1000, 2000], "flywheel.inertia_kgm2": [0.5, 1.0]}}).to_dict()
    page = render_report(sweep)
    assert "Sweep: 4 points" in page and "free_force_vertical_amplitude_n against speed_rpm" in page
    kinetostatic = run_model("kinetostatic", preset("thesis-1cyl-nogas")).to_dict()
    assert "torque_nm" in render_report(kinetostatic)


def test_cli_report(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(run_model("kinetostatic", preset("thesis-1cyl-gas")).to_dict()["spec"]))
    out = tmp_path / "report.html"
    code = main(["report", str(spec), "--out", str(out), "-o", "steps_per_rev=100", "-o", "settle_cycles=0",
                 "-o", "harmonics=40"])
    assert code == 0, capsys.readouterr().err
    assert "Numerical Result" in out.read_text()


def test_a_run_off_its_nominal_speed_says_the_speed_it_ran_at():
    """Issue 13: a label with a speed shows the actual mean speed next to the nominal one when they differ."""
    from backend.report import render_report, speed_text

    result = {"model": "mbs", "status": "succeeded", "spec": {"speed_rpm": 4000.0, "name": "x"},
              "scalars": {"mean_speed_rpm": 4003.24}, "series": {}, "warnings": []}
    assert speed_text(result) == "4000.0 rpm (ran at 4003.2 rpm)"
    assert "ran at 4003.2 rpm" in render_report(result)
    result["scalars"]["mean_speed_rpm"] = 4000.02  # the same at the shown precision: nominal only
    assert speed_text(result) == "4000.0 rpm"

"""The Table-14 metric as the thesis defines it: max|MBS - reference| / max|MBS| over the cycle (appendix 11)."""

import numpy as np
import pytest

from engines.models import run_model
from engines.presets import preset
from engines.studies.compare import largest_difference
from engines.studies.thesis import case_spec


def cells_by_numpy(mbs, reference, grid) -> dict:
    """The appendix' columns computed directly from the two series."""
    mbs, reference = np.asarray(mbs, float), np.asarray(reference, float)
    gap = mbs - reference
    i = int(np.flatnonzero(np.abs(gap) == np.abs(gap).max())[0])
    amplitude = max(mbs.max(), -mbs.min())
    return {"mbs_value": mbs[i], "reference_value": reference[i], "difference": abs(gap[i]),
            "mbs_amplitude": amplitude, "relative_difference": abs(gap[i]) / amplitude, "angle_deg": grid[i]}


def test_every_compare_cell_equals_the_series_computed_independently():
    result = run_model("compare", preset("thesis-2cyl-gas"), {"steps_per_rev": 200, "settle_cycles": 1,
                                                               "error_estimate": False})
    assert result.ok, result.message
    grid = np.asarray(result.series["shaft_deg"])
    models = result.series["models"]
    assert len(result.scalars["differences"]) == 5
    for cell in result.scalars["differences"]:
        name = cell["quantity"]
        if name.startswith("section_moment_nm["):
            k = int(name[len("section_moment_nm["):-1]) - 1
            mbs, ref = models["mbs"]["section_moment_nm"][k], models[cell["reference"]]["section_moment_nm"][k]
        else:
            mbs, ref = models["mbs"][name], models[cell["reference"]][name]
        expected = cells_by_numpy(mbs, ref, grid)
        if expected["mbs_amplitude"] < 1e-9:  # an inline engine's horizontal free force: zero, no relative metric
            assert cell["relative_difference"] is None
            continue
        for column, value in expected.items():
            assert cell[column] == pytest.approx(value, rel=1e-12, abs=1e-12), (name, column)
    torque = next(c for c in result.scalars["differences"] if c["quantity"] == "torque_nm")
    assert torque["mbs_amplitude"] > 0.5 * np.ptp(models["mbs"]["torque_nm"])  # not the half peak-to-peak


@pytest.mark.parametrize("printed", [
    # Numerical Result 1 (J_F 1 kg m^2) and 2 (J_F 0.05): MBS, kinetostatic, difference, MBS amplitude, rel. difference
    {"inertia": 1.0, "mbs": 164.35, "kinetostatic": 180.43, "difference": 16.08, "amplitude": 183.84, "rel": 0.0875},
    {"inertia": 0.05, "mbs": 355.81, "kinetostatic": 180.43, "difference": 175.38, "amplitude": 355.81, "rel": 0.4929},
])
def test_the_thesis_printed_free_force_rows(printed):
    """One cylinder at 750 rpm: the kinetostatic column depends on the mass forces only and is our model's value
    (180.43 N at TDC); the MBS curve is ours with the thesis' printed MBS value at the angle of the biggest
    difference and its amplitude. The metric then reproduces the printed difference and relative difference;
    half peak-to-peak or a doubled denominator would not."""
    kin = run_model("kinetostatic", case_spec(1, 750.0, printed["inertia"]), {"step_deg": 0.5})
    grid = np.asarray(kin.series["shaft_deg"])
    reference = np.asarray(kin.series["free_force_vertical_n"])
    at = int(np.argmax(reference))
    assert round(float(reference[at]), 2) == printed["kinetostatic"]
    mbs = reference.copy()
    mbs[at] = printed["mbs"]
    if printed["amplitude"] != printed["mbs"]:  # the MBS maximum lies next to it (the thesis' curve peaks later)
        mbs[at + 1] = printed["amplitude"]
    cell = largest_difference(mbs, reference, grid)
    assert round(cell["mbs_value"], 2) == printed["mbs"]
    assert round(cell["reference_value"], 2) == printed["kinetostatic"]
    assert round(cell["difference"], 2) == printed["difference"]
    assert round(cell["mbs_amplitude"], 2) == printed["amplitude"]
    assert round(cell["relative_difference"], 4) == printed["rel"]


def test_the_parametric_frequency_model_takes_most_of_the_section_moment_difference():
    """thesis-4cyl-gas at 4000 rpm: the Table-14 section-moment metric against the classic frequency model is
    8-13 %; with ``parametric`` (the varying inertia and the gas moment at the vibrating angle) 2.6-4.5 %
    (measured): the larger part of the difference the thesis reports is that physics, not the MBS."""
    spec = preset("thesis-4cyl-gas")
    metric = {}
    for parametric in (False, True):
        result = run_model("compare", spec, {"parametric": parametric, "error_estimate": False})
        assert result.ok, result.message
        assert result.series["models"]["frequency"] and result.scalars["frequency"]["parametric"] is parametric
        metric[parametric] = [c["relative_difference"] for c in result.scalars["differences"]
                              if c["quantity"].startswith("section_moment_nm[")]
    assert len(metric[True]) == 3
    for classic, parametric in zip(metric[False], metric[True], strict=True):
        assert classic > 0.06 and parametric < 0.45 * classic

"""The MBS vs kinetostatic comparison per order (engines.studies.orders), checked by a direct complex DFT."""

import numpy as np
import pytest

from engines.cranktrain_mbs.options import MbsOptions
from engines.cranktrain_mbs.steady import run_mbs
from engines.kinetostatic.balancing import ORDERS
from engines.kinetostatic.model import KinetostaticOptions, run_kinetostatic
from engines.models import run_model
from engines.presets import preset
from engines.studies.orders import order_comparison

STEPS = 200  # steps per revolution; at constant speed the MBS is exact up to the Newton tolerance


def ellipse_axes_by_fft(vertical, horizontal, revolutions):
    """|W_+| + |W_-| per order from numpy's FFT of the complex signal w = vertical + i horizontal: bin j is
    the part turning with the crank at order j / revolutions, bin N - j the part turning against it."""
    w = np.asarray(vertical) + 1j * np.asarray(horizontal)
    spectrum = np.fft.fft(w) / w.size
    out = []
    for order in ORDERS:
        j = order * revolutions
        assert j == int(j)
        out.append(abs(spectrum[int(j)]) + abs(spectrum[w.size - int(j)]))
    return np.array(out)


@pytest.mark.parametrize("name", ["example-i4-lanchester", "example-v8-crossplane"])
def test_constant_speed_mbs_orders_equal_the_kinetostatic_tables(name):
    spec = preset(name)
    mbs = run_mbs(spec, MbsOptions(constant_speed=True, settle_cycles=0, steps_per_rev=STEPS))
    assert mbs.ok, mbs.message
    kin = run_kinetostatic(spec, KinetostaticOptions(step_deg=360 / STEPS))
    rows = order_comparison(mbs, kin)
    assert len(rows) == 2 * len(ORDERS)
    revolutions = round(spec.cycle_deg / 360)
    series = {"free_force_n": ("free_force_vertical_n", "free_force_horizontal_n"),
              "free_moment_nm": ("free_moment_transverse_nm", "free_moment_vertical_nm")}
    tables = {"free_force_n": "free_force_by_order_n", "free_moment_nm": "free_moment_by_order_nm"}
    for quantity, (v, h) in series.items():
        ours = [r for r in rows if r["quantity"] == quantity]
        assert [r["order"] for r in ours] == list(ORDERS)
        direct = ellipse_axes_by_fft(mbs.series[v], mbs.series[h], revolutions)
        got = np.array([r["mbs"] for r in ours])
        np.testing.assert_allclose(got, direct, rtol=0, atol=1e-12 * max(direct.max(), 1.0))
        reference = np.array(kin.scalars[tables[quantity]])
        np.testing.assert_array_equal(np.array([r["kinetostatic"] for r in ours]), reference)
        largest = reference.max()
        assert largest > 1.0  # something to compare: the 2nd-order force (I4), the 1st-order moment (V8)
        np.testing.assert_allclose(direct, reference, rtol=0, atol=1e-9 * largest)
        assert max(r["relative_difference"] for r in ours) <= 1e-9


def test_compare_reports_the_orders():
    result = run_model("compare", preset("thesis-2cyl-gas"), {"steps_per_rev": 200, "settle_cycles": 1,
                                                               "error_estimate": False})
    assert result.ok, result.message
    rows = result.scalars["order_comparison"]
    assert {r["quantity"] for r in rows} == {"free_force_n", "free_moment_nm"} and len(rows) == 2 * len(ORDERS)
    force = {r["order"]: r for r in rows if r["quantity"] == "free_force_n"}
    assert force[1.0]["kinetostatic"] == pytest.approx(result.scalars["kinetostatic"]["free_force_by_order_n"][1])
    assert force[1.0]["difference"] == pytest.approx(force[1.0]["mbs"] - force[1.0]["kinetostatic"], abs=1e-9)
    assert force[1.0]["relative_difference"] < 0.1  # the free MBS turns near the nominal speed

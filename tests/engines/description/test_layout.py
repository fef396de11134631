"""Crank throws shared by cylinders, counterweights and balance shafts in the description."""

import pytest

from engines.description import from_dict, to_dict
from engines.description.errors import SpecError
from engines.presets import PRESETS, preset


def base(**changes) -> dict:
    data = to_dict(preset("example-vtwin90"))
    data.update(changes)
    return data


def test_tdc_and_axial_position_are_implied_by_the_throw():
    spec = preset("example-v8-crossplane")
    for cyl in spec.cylinders:
        throw = spec.throws[cyl.throw]
        assert cyl.tdc_deg == pytest.approx((throw.angle_deg + cyl.bank_deg) % 360.0)
    data = base()
    data["cylinders"] = [{"firing_deg": 315.0, "bank_deg": -45.0, "throw": 0},
                         {"firing_deg": 45.0, "bank_deg": 45.0, "throw": 0}]
    data["throws"] = [{"angle_deg": 0.0, "axial_position_m": 0.2}]
    spec = from_dict(data)
    assert [c.tdc_deg for c in spec.cylinders] == [315.0, 45.0]
    assert [c.axial_position_m for c in spec.cylinders] == [0.2, 0.2]
    assert spec.n_cranks == 1 and spec.shares_throws and spec.crankshaft.stiffness_nm_per_rad == ()


@pytest.mark.parametrize(("change", "path"), [
    (lambda d: d["cylinders"][0].update(tdc_deg=10.0, firing_deg=10.0), "cylinders[0].tdc_deg"),
    (lambda d: d["cylinders"][1].update(firing_deg=100.0), "cylinders[1].firing_deg"),
    (lambda d: d["cylinders"][1].update(throw=3), "cylinders[1].throw"),
    (lambda d: d["cylinders"][1].pop("throw"), "cylinders[1].throw"),
    (lambda d: d.update(throws=[]), "cylinders[0].throw"),
    (lambda d: d["throws"].append({"angle_deg": 90.0}), "throws[1]"),
    (lambda d: d["balancing"]["counterweights"][0].update(throw=1), "balancing.counterweights[0].throw"),
    (lambda d: d["balancing"].update(balance_shafts=[{"speed_ratio": 0, "unbalance_kgm": 0.01}]),
     "balancing.balance_shafts[0].speed_ratio"),
    (lambda d: d["balancing"].update(balance_shafts=[{"speed_ratio": 5, "unbalance_kgm": 0.01}]),
     "balancing.balance_shafts[0].speed_ratio"),
    (lambda d: d["cylinders"][0].update(tdc_deg=None, throw=None), "cylinders[0].tdc_deg"),
])
def test_inconsistent_layouts_name_the_field(change, path):
    data = base()
    change(data)
    with pytest.raises(SpecError) as err:
        from_dict(data)
    assert err.value.field == path, err.value


@pytest.mark.parametrize("name", list(PRESETS))
def test_round_trip(name):
    spec = preset(name)
    assert from_dict(to_dict(spec)) == spec


def test_old_descriptions_keep_their_meaning():
    spec = preset("thesis-4cyl-gas")
    assert spec.n_cranks == spec.n_cylinders and not spec.shares_throws and spec.balancing.empty
    assert [c.axial_position_m for c in spec.cylinders] == [0.0, 0.09, 0.18, 0.27]
    assert [round(c.angle_deg, 9) for c in spec.cranks] == [c.tdc_deg for c in spec.cylinders]

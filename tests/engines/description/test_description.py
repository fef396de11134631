"""The description: JSON round trip and field-naming errors, as properties over random descriptions."""

import copy
import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engines.description.cranktrain import Cranktrain, Geometry, from_dict, to_dict
from engines.description.errors import SpecError
from engines.presets import PRESETS, preset

finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def descriptions(draw):
    n = draw(st.integers(1, 6))
    cylinders = []
    for _ in range(n):
        tdc = draw(st.floats(-720, 720, **finite))
        firing = tdc % 360.0 + draw(st.sampled_from([0.0, 360.0]))
        cylinders.append({"tdc_deg": tdc, "firing_deg": firing,
                          "bank_deg": draw(st.floats(-180, 180, **finite)),
                          "axial_position_m": draw(st.floats(-1, 1, **finite))})
    r = draw(st.floats(0.01, 0.2, **finite))
    rod = draw(st.floats(2.2 * r, 2.0, **finite))
    load_kind = draw(st.sampled_from(["mean_gas", "constant", "damping", "none"]))
    load = {"kind": load_kind}
    if load_kind == "constant":
        load["moment_nm"] = draw(st.floats(-1000, 1000, **finite))
    if load_kind == "damping":
        load["coefficient_nms_per_rad"] = draw(st.floats(0, 10, **finite))
    sections = max(n - 1, 1)
    return {
        "name": draw(st.text(max_size=30)),
        "cycle": "four_stroke",
        "speed_rpm": draw(st.floats(1, 20000, **finite)),
        "cylinders": cylinders,
        "geometry": {"crank_radius_m": r, "rod_length_m": rod, "bore_m": draw(st.floats(0.01, 0.5, **finite)),
                     "pin_offset_m": draw(st.floats(-0.5, 0.5, **finite)) * r},
        "masses": {"piston_kg": draw(st.floats(0, 5, **finite)), "rod_kg": draw(st.floats(0, 5, **finite)),
                   "rod_inertia_kgm2": draw(st.floats(0, 0.1, **finite)),
                   "rod_cg_from_big_end_m": draw(st.floats(0, 1, **finite)) * rod,
                   "crank_inertia_kgm2": draw(st.floats(1e-4, 1, **finite)),
                   "crank_rotating_kg": draw(st.floats(0, 5, **finite))},
        "crankshaft": {"stiffness_nm_per_rad": draw(st.lists(st.floats(1e3, 1e7, **finite),
                                                              min_size=sections, max_size=sections)),
                       "relative_damping_nms_per_rad": [draw(st.floats(0, 10, **finite))],
                       "absolute_damping_nms_per_rad": [0.0] * n},
        "flywheel": {"inertia_kgm2": draw(st.floats(0, 5, **finite))},
        "load": load,
        "gas": {"kind": draw(st.sampled_from(["none", "default"])), "harmonics": draw(st.integers(1, 100)),
                "crankcase_pressure_pa": 1e5},
    }


@settings(max_examples=150, deadline=None)
@given(descriptions())
def test_valid_description_round_trips_through_json(data):
    spec = from_dict(data)
    again = from_dict(json.loads(json.dumps(to_dict(spec))))
    assert again == spec
    assert to_dict(again) == to_dict(spec)


# (path, invalid value): each must be rejected with that path named.
INVALID = [
    ("speed_rpm", 0), ("speed_rpm", -5), ("speed_rpm", float("nan")), ("speed_rpm", "fast"),
    ("cycle", "six_stroke"), ("name", 5),
    ("geometry.crank_radius_m", 0), ("geometry.rod_length_m", 0.04), ("geometry.bore_m", -0.08),
    ("geometry.pin_offset_m", 0.5), ("masses.piston_kg", -1), ("masses.crank_inertia_kgm2", 0),
    ("masses.rod_cg_from_big_end_m", 0.2), ("masses.rod_kg", True),
    ("flywheel.inertia_kgm2", -1), ("flywheel.stiffness_nm_per_rad", 0),
    ("load.kind", "brake"), ("gas.kind", "diesel"), ("gas.harmonics", 0), ("gas.harmonics", 2.5),
    ("gas.crankcase_pressure_pa", -1),
    ("crankshaft.stiffness_nm_per_rad", [1e5, 2e5, 3e5]), ("crankshaft.relative_damping_nms_per_rad", -2),
    ("cylinders[1].firing_deg", 600), ("cylinders[0].tdc_deg", 1000), ("cylinders[1].bank_deg", 200),
    ("cylinders", []), ("geometry.unknown_field", 1), ("geometry", 3),
]


def _set_path(data, path, value):
    parts = path.replace("[", ".[").split(".")
    target = data
    for part in parts[:-1]:
        target = target[int(part[1:-1])] if part.startswith("[") else target[part]
    last = parts[-1]
    if last.startswith("["):
        target[int(last[1:-1])] = value
    else:
        target[last] = value


@pytest.mark.parametrize(("path", "value"), INVALID)
def test_invalid_field_is_rejected_with_its_name(path, value):
    data = to_dict(preset("thesis-2cyl-gas"))
    _set_path(data, path, value)
    with pytest.raises(SpecError) as info:
        from_dict(data)
    assert info.value.field == path, str(info.value)
    assert path in str(info.value)


@settings(max_examples=100, deadline=None)
@given(descriptions(), st.sampled_from(INVALID))
def test_any_invalid_field_in_a_random_description_is_named(data, case):
    path, value = case
    if path.startswith("cylinders[1]") and len(data["cylinders"]) < 2:
        path = path.replace("[1]", "[0]")
    data = copy.deepcopy(data)
    if path.startswith("masses.rod_cg"):
        value = data["geometry"]["rod_length_m"] * 1.5
    if path == "geometry.rod_length_m":
        value = data["geometry"]["crank_radius_m"] * 0.9
    if path.startswith("crankshaft.stiffness"):
        value = [1e5] * (len(data["cylinders"]) + 2)
    _set_path(data, path, value)
    with pytest.raises(SpecError) as info:
        from_dict(data)
    assert info.value.field == path, str(info.value)


def test_missing_required_field_is_named():
    data = to_dict(preset("thesis-1cyl-gas"))
    del data["geometry"]["bore_m"]
    with pytest.raises(SpecError, match=r"^geometry.bore_m: is required"):
        from_dict(data)


def test_error_names_the_allowed_range():
    with pytest.raises(SpecError, match=r"bore_m: must be in \(0, 1\] m, got -0.08"):
        Geometry(crank_radius_m=0.045, rod_length_m=0.15, bore_m=-0.08)


@pytest.mark.parametrize("name", PRESETS)
def test_presets_are_valid_and_round_trip(name):
    spec = preset(name)
    assert isinstance(spec, Cranktrain)
    assert from_dict(json.loads(json.dumps(to_dict(spec)))) == spec


def test_derived_quantities_of_the_thesis_engine():
    spec = preset("thesis-4cyl-gas")
    assert spec.geometry.rod_ratio == pytest.approx(0.3, rel=1e-15)
    # 4 * pi/4 * 0.08^2 * 0.09 m^3 = 1.8096 litres.
    assert spec.displacement_m3 == pytest.approx(4 * 3.141592653589793 / 4 * 0.08**2 * 0.09, rel=1e-12)
    assert spec.crankshaft.stiffness_nm_per_rad == (400000.0,) * 3
    assert spec.crankshaft.absolute_damping_nms_per_rad == (0.0,) * 4

"""The edge schemas mirror the engines' description exactly; error paths come out dotted."""

from dataclasses import MISSING, fields

import pytest

import engines.description.cranktrain as description
from backend.core.errors import loc_path
from backend.jobs.limits import check_steps, estimate_steps
from backend.schemas.description import MIRRORS
from engines.presets import preset


@pytest.mark.parametrize("schema", list(MIRRORS), ids=lambda s: s.__name__)
def test_schema_mirrors_the_dataclass(schema):
    cls = MIRRORS[schema]
    assert list(schema.model_fields) == [f.name for f in fields(cls)]
    for f in fields(cls):
        model_field = schema.model_fields[f.name]
        if f.default is MISSING and f.default_factory is MISSING:
            assert model_field.is_required(), f.name
        elif f.default is not MISSING and not isinstance(f.default, tuple):
            assert model_field.default == f.default, f.name
        elif isinstance(f.default, tuple):
            assert tuple(model_field.get_default(call_default_factory=True)) == f.default, f.name
    assert schema.model_config["extra"] == "forbid"


def test_schema_defaults_are_the_engine_defaults():
    from backend.schemas.description import CranktrainIn

    spec = preset("thesis-2cyl-gas")
    data = description.to_dict(spec)
    assert description.from_dict(CranktrainIn.model_validate(data).engine_dict()) == spec


@pytest.mark.parametrize(("loc", "path"), [
    (("body", "geometry", "rod_length_m"), "geometry.rod_length_m"),
    (("body", "cylinders", 0, "tdc_deg"), "cylinders[0].tdc_deg"),
    (("body", "spec", "crankshaft", "stiffness_nm_per_rad", "list[float]", 1),
     "spec.crankshaft.stiffness_nm_per_rad[1]"),
    (("query", "limit"), "limit"),
])
def test_loc_path(loc, path):
    assert loc_path(loc) == path


class Opts:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def test_step_estimates():
    spec = preset("thesis-2cyl-gas")
    steps, path, _ = estimate_steps(spec, Opts(steps_per_rev=400, settle_cycles=2, cycles=1))
    assert steps == pytest.approx(400 * 3 * 2) and path == "options.steps_per_rev"
    steps, _, _ = estimate_steps(spec, Opts(steps_per_rev=100, speed_from_rpm=1000, speed_to_rpm=3000,
                                            rate_rpm_per_s=1000))
    assert steps == pytest.approx(100 * 2 * (2000 / 60))  # 2 s at a mean 2000 rpm
    steps, path, _ = estimate_steps(spec, Opts(speed_from_rpm=1000, speed_to_rpm=7000, speed_step_rpm=0.001))
    assert path == "options.speed_step_rpm" and steps == pytest.approx(6e6 + 1)
    assert estimate_steps(spec, Opts(step_deg=0.5)) is None
    path, message = check_steps(spec, Opts(steps_per_rev=1e6, cycles=10), 5_000_000)
    assert path == "options.steps_per_rev" and "CRANKSIM_MAX_STEPS" in message
    assert check_steps(spec, Opts(steps_per_rev=400, cycles=1), 5_000_000) is None

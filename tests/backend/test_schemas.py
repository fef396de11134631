"""The edge schemas mirror the engines' description exactly; error paths come out dotted."""

from dataclasses import MISSING, fields

import pytest

import engines.description.cranktrain as description
from backend.core.errors import loc_path
from backend.jobs.limits import Limits, over_limits
from backend.schemas.description import MIRRORS
from engines.core.cost import generic_estimate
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


def test_generic_step_estimate():
    """A model without its own estimate (the test model) gets one from its option names."""
    spec = preset("thesis-2cyl-gas")
    cost = generic_estimate(spec, Opts(steps_per_rev=400, settle_cycles=2, cycles=1))
    assert cost.steps == pytest.approx(400 * 3 * 2) and cost.steps_options == ("options.steps_per_rev",)
    assert generic_estimate(spec, Opts(step_deg=0.5)).steps == 0
    (path, message), = over_limits(generic_estimate(spec, Opts(steps_per_rev=1e6, cycles=10)), Limits(5_000_000))
    assert path == "options.steps_per_rev" and "CRANKSIM_MAX_STEPS" in message
    assert over_limits(generic_estimate(spec, Opts(steps_per_rev=400, cycles=1)), Limits(5_000_000)) == []

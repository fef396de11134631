"""Property-based fuzzing of the OpenAPI schema (schemathesis): no request may yield a 5xx or a non-JSON body.

Every operation gets ``FUZZ_EXAMPLES`` generated requests, valid and invalid ones, against the app in
process with a running job store and one worker; the whole test stays well under a minute.
"""

import json

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from backend.main import create_app
from engines.description import to_dict
from engines.presets import PRESETS, preset
from tests.backend.conftest import make_settings

schemathesis = pytest.importorskip("schemathesis")

FUZZ_EXAMPLES = 60  # Generated requests per operation.
TOKEN = "fuzz-token"  # The app requires it, so schemathesis also checks that bad tokens are refused.
AUTH = {"Authorization": f"Bearer {TOKEN}"}
# Ranges are checked by the engines, not written into the schema (one source of truth), so a
# schema-valid description may still get 422: schemathesis' positive-data check does not apply.
EXCLUDED = [schemathesis.checks.positive_data_acceptance]


@pytest.fixture(scope="module")
def fuzz_app(tmp_path_factory):
    app = create_app(settings=make_settings(tmp_path_factory.mktemp("fuzz"), WORKERS=1, TEST_MODELS=False,
                                            JOB_TIMEOUT_S=5.0, API_TOKEN=TOKEN))
    with TestClient(app):  # runs the lifespan: store and runner up for the whole module
        yield app


@pytest.fixture(scope="module")
def api_schema(fuzz_app):
    return schemathesis.openapi.from_asgi("/openapi.json", fuzz_app)


OPERATIONS = [  # (method, path) of every documented operation; a test checks the list is complete.
    ("GET", "/api/health"), ("GET", "/api/presets"), ("GET", "/api/presets/{name}"), ("GET", "/api/models"),
    ("POST", "/api/validate"), ("POST", "/api/jobs"), ("GET", "/api/jobs"), ("GET", "/api/jobs/{job_id}"),
    ("DELETE", "/api/jobs/{job_id}"), ("GET", "/api/jobs/{job_id}/result"),
]


def check(case) -> None:
    response = case.call(headers=AUTH)
    where = f"{case.method} {case.formatted_path}"
    assert response.status_code < 500, f"{where}: {response.status_code} {response.text[:500]}"
    content_type = response.headers.get("content-type") or [""]
    if (content_type[0] if isinstance(content_type, list) else content_type).startswith("application/json"):
        body = json.loads(response.text, parse_constant=lambda c: pytest.fail(f"{where}: non-JSON constant {c}"))
        if response.status_code >= 400:
            assert set(body) == {"error", "detail", "fields"}, f"{where}: {body}"
    case.validate_response(response, excluded_checks=EXCLUDED, headers=AUTH)


def test_operations_list_is_complete(api_schema):
    documented = {(op.ok().method.upper(), op.ok().path) for op in api_schema.get_all_operations()}
    assert documented == set(OPERATIONS)


@pytest.mark.parametrize(("method", "path"), OPERATIONS)
def test_no_server_errors(api_schema, method, path):
    operation = api_schema[path][method]

    @given(case=operation.as_strategy())
    @settings(max_examples=FUZZ_EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck), database=None)
    def fuzz(case):
        check(case)

    fuzz()


def _leaves(value, path=()):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _leaves(v, (*path, i))
    else:
        yield path, value


def _set(tree, path, value):
    for key in path[:-1]:
        tree = tree[key]
    tree[path[-1]] = value


PRESET_LEAVES = {name: [p for p, v in _leaves(to_dict(preset(name))) if isinstance(v, int | float)]
                 for name in PRESETS}
EXTREMES = st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 1.7976931348623157e308, 5e-324, -1.0, 720.0,
                            1e6, 30000.0, 2**53, -(2**63)])
NUMBERS = st.one_of(EXTREMES, st.floats(allow_nan=False, allow_infinity=False), st.integers(-(10**20), 10**20))


@st.composite
def mutated_preset(draw):
    """A preset with a few numeric fields replaced by extreme or random numbers (structure stays valid)."""
    name = draw(st.sampled_from(sorted(PRESETS)))
    spec = to_dict(preset(name))
    for path in draw(st.lists(st.sampled_from(PRESET_LEAVES[name]), min_size=1, max_size=4, unique=True)):
        _set(spec, path, draw(NUMBERS))
    return spec


@given(spec=mutated_preset(), model=st.sampled_from(["kinetostatic", "analytic", "frequency"]))
@settings(max_examples=FUZZ_EXAMPLES * 2, deadline=None, suppress_health_check=list(HealthCheck), database=None)
def test_extreme_descriptions_never_5xx(fuzz_app, spec, model):
    """Valid structure, extreme values: 200 with finite numbers or 422, never 5xx (validate and submit)."""
    client = TestClient(fuzz_app)
    r = client.post("/api/validate", json=spec, headers=AUTH)
    assert r.status_code in (200, 422), r.text
    json.loads(r.text, parse_constant=lambda c: pytest.fail(f"non-JSON constant {c}"))
    if model in [m["name"] for m in client.get("/api/models", headers=AUTH).json()]:
        r = client.post("/api/jobs", json={"model": model, "spec": spec}, headers=AUTH)
        assert r.status_code in (202, 422), r.text

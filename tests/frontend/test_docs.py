"""/docs (Swagger UI) and /redoc render the API from assets the server serves itself, with every off-site request
blocked: headless Chromium against a real ``cranksim serve``."""

import json
import urllib.request

import pytest

pytestmark = pytest.mark.browser
REDOC_LOGO = "https://cdn.redoc.ly/redoc/logo-mini.svg"  # ReDoc's "powered by" badge: blocked, nothing else misses it.


@pytest.fixture
def offline_page(browser, server_url):
    """A page whose requests to anything but the server are aborted (and recorded)."""
    context = browser.new_context(viewport={"width": 1280, "height": 800}, base_url=server_url)
    blocked = []

    def only_the_server(route):
        if route.request.url.startswith(server_url):
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort()

    context.route("**/*", only_the_server)
    page = context.new_page()
    errors = []
    page.on("pageerror", lambda err: errors.append(str(err)))
    page.set_default_timeout(20_000)
    yield page, blocked
    context.close()
    assert not errors, f"JavaScript errors: {errors}"


def operations(server_url) -> list[tuple[str, str]]:
    with urllib.request.urlopen(f"{server_url}/openapi.json", timeout=10) as answer:
        paths = json.load(answer)["paths"]
    return [(method.upper(), path) for path, item in paths.items() for method in item]


def test_swagger_ui_renders_every_operation_offline(offline_page, server_url):
    page, blocked = offline_page
    page.goto("/docs")
    expected = operations(server_url)
    page.wait_for_function("n => document.querySelectorAll('.opblock').length >= n", arg=len(expected))
    shown = page.evaluate("() => [...document.querySelectorAll('.opblock')].map(b => [b.querySelector("
                          "'.opblock-summary-method').textContent, b.querySelector('.opblock-summary-path')"
                          ".dataset.path])")
    assert sorted(map(tuple, shown)) == sorted(expected)
    assert not blocked, f"/docs asked for off-site assets: {blocked}"


def test_redoc_renders_offline(offline_page):
    page, blocked = offline_page
    page.goto("/redoc")
    page.wait_for_function("() => document.body.innerText.includes('/api/jobs/{job_id}/result')")
    assert page.locator("h1").first.text_content().startswith("cranksim")
    assert set(blocked) <= {REDOC_LOGO}, f"/redoc asked for off-site assets: {blocked}"

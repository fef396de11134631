"""The engine drawing follows the description: adding a cylinder, a throw or a balance shaft changes it."""

import os
from pathlib import Path

SHOTS = Path(os.environ.get("CRANKSIM_SCREENSHOT_DIR", "/tmp/shots"))  # Where the screenshots go.


def signature(page) -> str:
    return page.locator("#engine-drawing").get_attribute("data-signature")


def test_engine_drawing_changes_with_cylinders_throws_and_balance_shafts(page):
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.goto("/")
    page.wait_for_selector("body[data-ready=true]")
    page.select_option("#preset", "example-v8-crossplane")
    page.wait_for_selector('#engine-drawing rect.cylinder[data-cylinder="8"]')
    page.wait_for_selector("#validation-status[data-state=valid]")
    drawing = page.locator("#engine-drawing")
    assert drawing.locator("rect.cylinder").count() == 8 and drawing.locator("line.throw").count() == 4
    page.screenshot(path=str(SHOTS / "engine_v8.png"), full_page=False)
    drawing.screenshot(path=str(SHOTS / "engine_v8_drawing.png"))

    before = signature(page)
    page.locator('button[data-add-to="throws"]').click()
    assert drawing.locator("line.throw").count() == 5 and signature(page) != before

    before = signature(page)
    page.locator('button[data-add-to="balancing.balance_shafts"]').click()
    assert drawing.locator("circle.balance-shaft").count() == 1 and signature(page) != before

    page.select_option("#preset", "example-i3")
    page.wait_for_function("document.querySelectorAll('#engine-drawing rect.cylinder').length === 3")
    before, cylinders = signature(page), drawing.locator("rect.cylinder").count()
    page.get_by_role("button", name="Add cylinder").click()
    page.wait_for_function(f"document.querySelectorAll('#engine-drawing rect.cylinder').length === {cylinders + 1}")
    assert signature(page) != before

    page.select_option("#preset", "example-i4-lanchester")
    page.wait_for_function("document.querySelectorAll('#engine-drawing circle.balance-shaft').length === 2")
    page.wait_for_selector("#validation-status[data-state=valid]")
    page.locator('button[data-model="balance"]').click()
    page.wait_for_selector("#orders-body table")
    page.wait_for_timeout(500)
    page.locator("#orders").scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / "engine_i4_balance.png"), full_page=True)

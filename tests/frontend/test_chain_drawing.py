"""The drawing of the torsional chain follows the description: one disk per element of the frequency model's
chain (Mendes: flywheel, six cranks, gear train, pulley), and a free-end disk added in the form appears."""

import os
from pathlib import Path

from engines.presets import preset
from engines.torsion.assembly import equivalent_model

from .test_page import start_page

SHOTS = Path(os.environ.get("CRANKSIM_SCREENSHOT_DIR", "/tmp/shots"))  # Where the screenshots go.
DISKS = "#chain-drawing .chain-disk"


def test_chain_drawing_has_a_disk_per_element_and_follows_an_added_free_end_disk(page):
    SHOTS.mkdir(parents=True, exist_ok=True)
    start_page(page, "mendes-2008-i6-diesel")
    names = list(equivalent_model(preset("mendes-2008-i6-diesel")).names)
    page.wait_for_function(f"document.querySelectorAll('{DISKS}').length === {len(names)}")
    drawn = page.locator(DISKS).evaluate_all("nodes => nodes.map(n => n.dataset.element)")
    assert drawn == names  # the frequency model's elements, load side first
    assert page.locator("#chain-drawing .chain-spring").count() == len(names) - 1
    pulley, gear = (float(page.locator(f'{DISKS}[data-element="{n}"]').get_attribute("ry")) for n in ("pulley",
                                                                                                      "gear train"))
    assert pulley > gear  # sized by inertia: 0.017 against 0.009 kg m^2
    page.locator("#chain-drawing").screenshot(path=str(SHOTS / "chain_mendes.png"))

    before = page.locator("#chain-drawing").get_attribute("data-signature")
    page.locator('button[data-add-to="free_end"]').click()
    page.wait_for_function(f"document.querySelectorAll('{DISKS}').length === {len(names) + 1}")
    assert page.locator("#chain-drawing").get_attribute("data-signature") != before
    page.locator("#chain-drawing").scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / "chain.png"), full_page=False)

    start_page(page, "example-i4-dual-mass-flywheel")
    page.wait_for_selector("#chain-drawing .chain-spring.dmf")
    assert page.locator(DISKS).count() == len(equivalent_model(preset("example-i4-dual-mass-flywheel")).names)
    page.locator("#chain-drawing").screenshot(path=str(SHOTS / "chain_dmf.png"))
    start_page(page, "example-i6-viscous-damper")
    page.wait_for_selector("#chain-drawing .chain-disk.ring")
    page.locator("#chain-drawing").screenshot(path=str(SHOTS / "chain_viscous.png"))

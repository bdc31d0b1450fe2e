"""Example 10: a picture of a coordinated grasp, taken in a real (headless) browser.

Runs the default grasp (the can, cylindrical mode, Fig. 20 program) with Meshcat, then
opens the live Meshcat page in Debian's Chromium (via Playwright) and saves a screenshot
of the final state — the can held 12 cm above the table — to the path given (default
``diagrams/grasp_cylinder.png``, the README's picture).

    python examples/10_grasp_picture.py [OUT.png]
"""

import shutil
import sys
from pathlib import Path

from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario
from hand_drake.visualization import start_meshcat

CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]


def main(out="diagrams/grasp_cylinder.png"):
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium")
    if chromium is None:
        sys.exit("needs Debian's chromium (apt-get install chromium) for the screenshot")
    meshcat = start_meshcat()
    meshcat.SetCameraPose([0.84, 0.3, 0.68], [0.59, 0.0, 0.45])
    result = run_episode(Scenario(), meshcat=meshcat)
    r = result.report
    print(f"grasp: {'success' if r['success'] else 'FAILED: ' + r['failure_reason']}, lifted "
          f"{r['lift_height_m'] * 100:.1f} cm")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 960, "height": 640})
        page.goto(meshcat.web_url())
        page.wait_for_timeout(4000)
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        page.locator("canvas").first.screenshot(path=out)
        browser.close()
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])

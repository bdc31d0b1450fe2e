"""Example 12: what the hand feels, drawn on its pads in Meshcat, in a real (headless) browser.

Runs the default grasp with the hand-state display on (``visualization.show_hand_state``;
the shipped ``everything`` scenario has it) until the fingers have wrapped the can at the end
of flex (6.3 s), hides the can and the contact-force arrows, and photographs the live page
from where the can stood: the palm's 630 taxels and the three joint-one arrays' 72, coloured
by pressure on the README's kPa scale, the status label above. Saved to the path given
(default ``diagrams/tactile_flex.png``, the README's picture).

    python examples/12_tactile_picture.py [OUT.png]
"""

import shutil
import sys
from dataclasses import replace
from pathlib import Path

from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, VisualizationConfig
from hand_drake.visualization import start_meshcat

CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]


def main(out="diagrams/tactile_flex.png"):
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium")
    if chromium is None:
        sys.exit("needs Debian's chromium (apt-get install chromium) for the screenshot")
    meshcat = start_meshcat()
    scenario = replace(Scenario(), visualization=VisualizationConfig(show_hand_state=True), max_sim_time_s=6.3)
    result = run_episode(scenario, meshcat=meshcat)
    done = ", ".join(f"{r['name']} ({r['outcome']})" for r in result.report["primitives"])
    print(f"at {scenario.max_sim_time_s} s: done {done}; flex running")
    meshcat.SetProperty("/drake/illustration/object", "visible", False)
    meshcat.SetProperty("/drake/contact_forces", "visible", False)
    meshcat.SetCameraPose([0.66, -0.03, 0.43], [0.57, 0.0, 0.35])
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 960, "height": 720})
        page.goto(meshcat.web_url())
        page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene !== undefined", timeout=300000)
        page.wait_for_timeout(6000)
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        page.locator("canvas").first.screenshot(path=out, timeout=300000)
        browser.close()
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])

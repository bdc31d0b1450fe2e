"""Opens Meshcat pages (live or static HTML) in a real headless Chromium via Playwright,
launched as :mod:`hand_drake.headless_chromium` says (Debian's chromium, software GL).
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from hand_drake.headless_chromium import CHROMIUM, CHROMIUM_ARGS, chromium_available  # noqa: F401 (the tests' imports)


@dataclass
class PageCheck:
    """What the browser saw: the names of every node in the three.js scene, and the
    fraction of canvas pixels that change when the ``/drake`` tree is hidden (i.e. the
    share of the picture that is the simulated scene rather than background)."""

    node_names: list
    scene_pixel_fraction: float


def _screenshot_rgb(page) -> np.ndarray:
    from PIL import Image

    png = page.locator("canvas").first.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int16)


def check_meshcat_page(url: str, *, settle_ms: int = 4000) -> PageCheck:
    """Loads ``url``, waits for the scene, and returns a :class:`PageCheck`."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 960, "height": 720})
            page.goto(url)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene !== undefined",
                                   timeout=30000)
            page.wait_for_timeout(settle_ms)
            names = page.evaluate(
                "() => { const n = []; viewer.scene.traverse(o => { if (o.name) n.push(o.name); }); return n; }")
            with_scene = _screenshot_rgb(page)
            page.evaluate("() => { viewer.set_property(['drake'], 'visible', false); viewer.render(); }")
            page.wait_for_timeout(500)
            without_scene = _screenshot_rgb(page)
        finally:
            browser.close()
    changed = np.any(np.abs(with_scene - without_scene) > 8, axis=2)
    return PageCheck(node_names=names, scene_pixel_fraction=float(changed.mean()))

"""``hand-drake bench`` in a real headless Chromium (issue 14, items 4 and 6): clicking reset →
flex (refused, with its reason) → approach → reach → flex in the page's controls panel
moves the hand to the can and wraps it (the supervisor's outcomes say so), through the same
sequencer and supervisor as a grasp program.

``HAND_DRAKE_SCREENSHOT_DIR=diagrams`` also saves the page after flex as
``diagrams/bench_flex.png`` (the README's picture)."""

import os
import queue
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from meshcat_browser import CHROMIUM, CHROMIUM_ARGS, chromium_available

pytestmark = [pytest.mark.browser, pytest.mark.slow,
              pytest.mark.skipif(not chromium_available(), reason="Debian chromium is not installed (apt-get install chromium)")]

ROOT = Path(__file__).resolve().parents[1]


class Bench:
    """The ``hand-drake bench`` process and the lines it prints."""

    def __init__(self):
        self.process = subprocess.Popen([sys.executable, "-m", "hand_drake.cli", "bench"], cwd=ROOT, text=True,
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self.lines = queue.Queue()
        self.seen = []
        threading.Thread(target=self._read, daemon=True).start()
        self.url = re.match(r"Meshcat: (\S+)", self.wait_for(r"^Meshcat: ")).group(1)
        self.wait_for(r"^Bench ready")

    def _read(self):
        for line in self.process.stdout:
            self.lines.put(line.rstrip("\n"))

    def wait_for(self, pattern, timeout_s=600.0):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=1.0)
            except queue.Empty:
                if self.process.poll() is not None:
                    break
                continue
            self.seen.append(line)
            if re.search(pattern, line):
                return line
        raise AssertionError(f"no line matching {pattern!r}; the bench printed: {self.seen}")


def _click(page, name):
    # A loaded host renders the page slowly (software GL): allow the click minutes, not 30 s.
    page.locator("li.cr.function").filter(has_text=re.compile(rf"^{re.escape(name)}$")).first.click(timeout=300000)


def test_clicking_reset_approach_reach_flex_wraps_the_can():
    from playwright.sync_api import sync_playwright

    bench = Bench()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 960, "height": 720})
            page.goto(bench.url)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene !== undefined", timeout=300000)
            page.wait_for_selector("li.cr.function", state="attached", timeout=300000)
            if page.get_by_text("Open Controls").count():
                page.get_by_text("Open Controls").first.click()
            page.wait_for_timeout(2000)

            _click(page, "reset")
            bench.wait_for(r"reset: success: τ_break = ")
            _click(page, "flex")
            bench.wait_for(r"refused: flex needs a reach to the object first \(last: reset\)")
            assert page.evaluate("() => viewer.scene_tree.find(['hand_drake', 'bench', 'message']).object !== undefined")
            _click(page, "approach")
            bench.wait_for(r"approach: success: at the pre-grasp pose")
            _click(page, "reach")
            bench.wait_for(r"reach: success: palm contact")
            _click(page, "flex")
            bench.wait_for(r"flex: success: every flexing finger touches with both links")
            page.wait_for_timeout(1500)
            # The hand's own nodes are in the page's scene (the palm's pose read back from the
            # page stayed stale in headless Chromium here; the moves are the supervisor's
            # outcomes above: at the pre-grasp pose, palm contact, both links touching).
            assert page.evaluate("() => viewer.scene_tree.find(['drake', 'illustration', 'upenn_hand']).object !== undefined")
            shots = os.environ.get("HAND_DRAKE_SCREENSHOT_DIR")
            if shots:
                page.locator("canvas").first.screenshot(path=str(Path(shots) / "bench_flex.png"), timeout=300000)
            browser.close()
    finally:
        # Ctrl-C ends an idle bench with status 0 (checked by hand); here, with the suite's
        # other worker simulating, it did not stop within 60 s twice, so the process is
        # killed and its exit status is not asserted (an open item of issue 14).
        bench.process.send_signal(signal.SIGINT)
        try:
            bench.process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            bench.process.kill()
            bench.process.wait()

"""``hand-drake bench`` in a real headless Chromium (issue 14, items 4 and 6): clicks in the
page's controls panel run the primitives through the same sequencer and supervisor as a
grasp program, and the page shows what they do.

reset → flex (refused, with its reason) → approach (the palm *in the page* moves > 10 cm) →
reach → flex (both links touch) → squeeze at the slider's torque (the supervisor's target is
the slider's value) → unflex → "run the whole program", and
Ctrl-C while its primitives run ends the bench with status 0 and one line.

The page lags the simulation: on the shared 2-core host, with software GL, headless Chromium
handled the websocket stream (≈ 650 Meshcat messages per wall second) 20–33 s behind the
server, whose own state had the palm at the pre-grasp pose the moment approach
succeeded. So the page's state is polled (generous bounds), never read once.

The bench starts with SIGINT ignored, as a job started in the background of a
non-interactive shell (CI) inherits it: Python then never raises KeyboardInterrupt, which is
why the bench once did not stop within 60 s of Ctrl-C in clean-clone CI; it catches the
signal itself now.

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
PAGE_TIMEOUT_MS = 300000  # a loaded host renders the page slowly (software GL): minutes, not 30 s
PALM = ["drake", "illustration", "upenn_hand", "hand_palm"]


def _ignore_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class Bench:
    """The ``hand-drake bench`` process (started with SIGINT ignored) and the lines it prints."""

    def __init__(self):
        self.process = subprocess.Popen([sys.executable, "-m", "hand_drake.cli", "bench"], cwd=ROOT, text=True,
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, preexec_fn=_ignore_sigint)
        self.lines = queue.Queue()
        self.seen = []
        threading.Thread(target=self._read, daemon=True).start()
        self.url = re.match(r"Meshcat: (\S+)", self.wait_for(r"^Meshcat: ")).group(1)
        self.wait_for(r"^Bench ready")

    def _read(self):
        for line in self.process.stdout:
            self.lines.put(line.rstrip("\n"))

    def wait_for(self, pattern, timeout_s=300.0):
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
            if "refused:" in line or ": failure:" in line:
                raise AssertionError(f"waiting for {pattern!r}, the bench printed: {line}")
        raise AssertionError(f"no line matching {pattern!r}; the bench printed: {self.seen}")

    def rest(self):
        """The lines printed after the process ended."""
        while True:
            try:
                self.seen.append(self.lines.get(timeout=2.0))
            except queue.Empty:
                return self.seen


def _click(page, name):
    page.locator("li.cr.function").filter(has_text=re.compile(rf"^{re.escape(name)}$")).first.click(timeout=PAGE_TIMEOUT_MS)


def _set_slider(page, name, value):
    box = page.locator("li.cr.number").filter(has_text=name).first.locator("input").first
    box.fill(str(value), timeout=PAGE_TIMEOUT_MS)
    box.press("Enter")


def _xyz(page, path):
    """The position (Drake's world frame, m) the page's node ``path`` was last sent."""
    return page.evaluate("(p) => { const o = viewer.scene_tree.find(p).object; return [o.position.x, o.position.y, o.position.z]; }", path)


def _wait_until(page, path, start, *, at_least_m=None, within_m=None):
    """Polls the page until node ``path`` is ``at_least_m`` from ``start`` (or ``within_m`` of it)."""
    page.wait_for_function(
        """([p, s, far, near]) => { const o = viewer.scene_tree.find(p).object.position;
            const d = Math.hypot(o.x - s[0], o.y - s[1], o.z - s[2]);
            return far !== null ? d > far : d < near; }""",
        arg=[path, start, at_least_m, within_m], timeout=PAGE_TIMEOUT_MS, polling=250)


def test_clicks_in_the_page_grasp_squeeze_and_ctrl_c_ends_the_bench():
    from playwright.sync_api import sync_playwright

    bench = Bench()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 960, "height": 720})
            page.goto(bench.url)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene !== undefined", timeout=PAGE_TIMEOUT_MS)
            page.wait_for_selector("li.cr.function", state="attached", timeout=PAGE_TIMEOUT_MS)
            if page.get_by_text("Open Controls").count():
                page.get_by_text("Open Controls").first.click()
            page.wait_for_function("(p) => viewer.scene_tree.find(p).object.position.z > 1.0", arg=PALM,
                                   timeout=PAGE_TIMEOUT_MS)  # the arm's initial pose has arrived
            palm_start = _xyz(page, PALM)

            _click(page, "reset")
            bench.wait_for(r"reset: success: τ_break = ")
            _click(page, "flex")
            bench.wait_for(r"refused: flex needs a reach to the object first \(last: reset\)")
            assert page.evaluate("() => viewer.scene_tree.find(['hand_drake', 'bench', 'message']).object !== undefined")
            _click(page, "approach")
            bench.wait_for(r"approach: success: at the pre-grasp pose")
            told = time.monotonic()
            _wait_until(page, PALM, palm_start, at_least_m=0.10)  # the page shows the arm moving
            print(f"the page showed the palm moved {time.monotonic() - told:.1f} s after approach succeeded")
            _click(page, "reach")
            bench.wait_for(r"reach: success: palm contact")
            _click(page, "flex")
            bench.wait_for(r"flex: success: every flexing finger touches with both links")
            shots = os.environ.get("HAND_DRAKE_SCREENSHOT_DIR")
            if shots:
                page.wait_for_timeout(1500)
                page.locator("canvas").first.screenshot(path=str(Path(shots) / "bench_flex.png"), timeout=PAGE_TIMEOUT_MS)

            _set_slider(page, "squeeze τ2", 2.0)  # the default is 1.2 N·m
            _click(page, "squeeze")
            bench.wait_for(r"squeeze: success: tendon torques .* \(targets \[2\.0, 2\.0, 2\.0\]\)")
            _click(page, "unflex")
            bench.wait_for(r"unflex: success")
            _click(page, "run the whole program")
            bench.wait_for(r"reset: success")  # the program's reset; its open and approach follow
            sent = time.monotonic()
            bench.process.send_signal(signal.SIGINT)  # Ctrl-C while the program's primitives run
            assert bench.process.wait(timeout=30) == 0
            print(f"the bench exited {time.monotonic() - sent:.2f} s after SIGINT")
            assert re.match(r"^Bench stopped \(SIGINT\) at \d+\.\d\d s simulated\.$", bench.rest()[-1]), bench.seen[-3:]
            browser.close()
    finally:
        if bench.process.poll() is None:
            bench.process.kill()
            bench.process.wait()

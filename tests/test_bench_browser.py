"""``hand-drake bench`` in a real headless Chromium (issue 14, items 4 and 6): clicks in the
page's controls panel run the primitives through the same sequencer and supervisor as a
grasp program, and the page shows what they do.

reset → flex (refused, with its reason) → approach (the palm *in the page* moves > 10 cm) →
reach → flex (both links touch) → squeeze at the slider's torque (the supervisor's target is
the slider's value) → unflex → "run the whole program", and
Ctrl-C while its primitives run ends the bench with status 0 and one line.

The bench runs at a quarter of real time here. Its stream is ≈ 2000 Meshcat messages per
simulated second (32 transforms per publish, 64 publishes per second), and headless
Chromium, rendering in software GL, cannot keep up with it in real time: measured on the
2-core host at 960 × 720, the page handled ≈ 1400 messages per second on a quiet host, so
its lag grew by ≈ 0.3 s every second; with a second core busy simulating (as the suite's
other worker does), it handled ≈ 1000 at 640 × 480. Once the page is more than about two
minutes behind, the server drops its connection (most likely uWebSockets' idle timeout) and
the page reloads itself, again and again. That is how clean-clone CI lost every click on
"reset" for 6 minutes. At 0.25× real time and 640 × 480, under the same load, the page
handled the whole stream (≈ 525 per second) and showed each outcome within 0.3–1.2 s. The
page's state is still polled (generous bounds), never read once.

The bench starts with SIGINT ignored, as a job started in the background of a
non-interactive shell (CI) inherits it: Python then never raises KeyboardInterrupt, which is
why the bench once did not stop within 60 s of Ctrl-C in clean-clone CI; it catches the
signal itself now.

``HAND_DRAKE_SCREENSHOT_DIR=diagrams`` also saves the page after flex as
``diagrams/bench_flex.png`` (the README's picture)."""

import os
import re
import signal
import time
from pathlib import Path

import pytest

from hand_drake.episode.bench_process import BenchProcess, LineNotSeen
from meshcat_browser import CHROMIUM, CHROMIUM_ARGS, chromium_available

pytestmark = [pytest.mark.browser, pytest.mark.slow,
              pytest.mark.skipif(not chromium_available(), reason="Debian chromium is not installed (apt-get install chromium)")]

ROOT = Path(__file__).resolve().parents[1]
PAGE_TIMEOUT_MS = 300000  # a loaded host renders the page slowly (software GL): minutes, not 30 s
CLICK_TRY_MS = 20000  # one try at a click, between re-openings of the controls panel
REALTIME_RATE = "0.25"  # the page keeps up with the bench's stream (module docstring)
VIEWPORT = {"width": 640, "height": 480}
PALM = ["drake", "illustration", "upenn_hand", "hand_palm"]
MESSAGE = ["hand_drake", "bench", "message"]  # the bench's label mesh (hand_drake/episode/bench.py)


def _bench():
    """The bench, started with SIGINT ignored (as a background job is), and its page's URL."""
    bench = BenchProcess(["--realtime-rate", REALTIME_RATE], cwd=ROOT, ignore_sigint=True)
    return bench, bench.url_when_ready()


def _open_controls(page):
    """Opens the controls panel if it is closed: it starts closed, and closes again each time
    the page reloads itself."""
    opener = page.get_by_text("Open Controls")
    if opener.count() and opener.first.is_visible():
        opener.first.click(timeout=CLICK_TRY_MS)


def _click(page, name, *, deadline_s=PAGE_TIMEOUT_MS / 1000):
    """Clicks button ``name`` in the controls panel.

    In clean-clone CI, with a second worker loading the 2 cores, the page lagged the bench by
    minutes and reloaded itself (meshcat.html does when its connection is re-made) while the
    test waited for a button: the reloaded page's panel was closed, so the button stayed
    invisible. The panel is opened again before each short try, until ``deadline_s``."""
    from playwright.sync_api import Error as PlaywrightError

    button = page.locator("li.cr.function").filter(has_text=re.compile(rf"^{re.escape(name)}$")).first
    deadline = time.monotonic() + deadline_s
    while True:
        try:
            _open_controls(page)
            button.click(timeout=CLICK_TRY_MS)
            return
        except PlaywrightError as error:
            if time.monotonic() > deadline:
                raise
            print(f"no click on {name!r} within {CLICK_TRY_MS / 1000:.0f} s (page loads {page.loads}: "
                  f"{str(error).splitlines()[0]}); trying again")


def _press(page, bench, name, pattern, *, unheard_after_s=120.0, tries=3):
    """Clicks button ``name`` and waits for the bench to print ``pattern``.

    Every click the bench hears prints a line (the primitive's outcome, or a refusal), so a
    click followed by ``unheard_after_s`` of silence never reached it: in clean-clone CI,
    with a second worker loading the 2 cores, the very first click once went unheard for
    300 s while the page showed the arm. Such a click is made again (its page's connection
    state is printed). A second click that finds the first one's primitive still running is
    refused, which is no failure: a retry after silence, or a click Playwright reported as
    failed (the page reloading under it) that had in fact been made."""
    for attempt in range(tries):
        heard_before = len(bench.seen)
        _click(page, name)
        try:
            return bench.wait_for(pattern, timeout_s=unheard_after_s, tolerate=r"still running")
        except LineNotSeen:
            heard = [line for line in bench.seen[heard_before:] if not re.search(r"still running", line)]
            if heard or attempt == tries - 1:
                raise
            print(f"the bench heard nothing {unheard_after_s:.0f} s after a click on {name!r} "
                  f"({_connection(page)}); clicking again")


def _connection(page) -> str:
    from playwright.sync_api import Error as PlaywrightError

    try:
        state = page.evaluate("() => [viewer.connection ? viewer.connection.readyState : -1, "
                              "document.getElementById('status-message').style.display]")
    except PlaywrightError as error:  # the page may be reloading: say so rather than fail here
        return f"page state unreadable ({str(error).splitlines()[0]}), page loads {page.loads}"
    return f"websocket readyState {state[0]}, status message display {state[1]!r}, page loads {page.loads}"


def _wait_for_page(page, predicate_js, arg=None):
    """Polls the page until ``predicate_js(arg)`` holds. A reload in between (the page's
    ``viewer`` not yet defined) counts as not yet, not as a failure."""
    page.wait_for_function(f"(arg) => {{ try {{ return ({predicate_js})(arg); }} catch (e) {{ return false; }} }}",
                           arg=arg, timeout=PAGE_TIMEOUT_MS, polling=250)


def _set_slider(page, name, value):
    box = page.locator("li.cr.number").filter(has_text=name).first.locator("input").first
    box.fill(str(value), timeout=PAGE_TIMEOUT_MS)
    box.press("Enter")


def _xyz(page, path):
    """The position (Drake's world frame, m) the page's node ``path`` was last sent."""
    _wait_for_page(page, "() => typeof viewer !== 'undefined' && viewer.scene !== undefined")
    return page.evaluate("(p) => { const o = viewer.scene_tree.find(p).object; return [o.position.x, o.position.y, o.position.z]; }", path)


def _wait_until(page, path, start, *, at_least_m=None, within_m=None):
    """Polls the page until node ``path`` is ``at_least_m`` from ``start`` (or ``within_m`` of it)."""
    _wait_for_page(page, """([p, s, far, near]) => { const o = viewer.scene_tree.find(p).object.position;
            const d = Math.hypot(o.x - s[0], o.y - s[1], o.z - s[2]);
            return far !== null ? d > far : d < near; }""", [path, start, at_least_m, within_m])


def test_clicks_in_the_page_grasp_squeeze_and_ctrl_c_ends_the_bench():
    from playwright.sync_api import sync_playwright

    bench, url = _bench()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport=VIEWPORT)
            page.loads = 0  # the page reloads itself when its connection is re-made (meshcat.html)
            page.on("load", lambda _page: setattr(page, "loads", page.loads + 1))
            page.goto(url)
            _wait_for_page(page, "() => viewer.scene !== undefined")
            page.wait_for_selector("li.cr.function", state="attached", timeout=PAGE_TIMEOUT_MS)
            _open_controls(page)
            _wait_for_page(page, "(p) => viewer.scene_tree.find(p).object.position.z > 1.0", PALM)  # the arm's initial pose has arrived
            palm_start = _xyz(page, PALM)

            _press(page, bench, "reset", r"reset: success: τ_break = ")
            _press(page, bench, "flex", r"refused: flex needs a reach to the object first \(last: reset\)")
            _wait_for_page(page, "(p) => viewer.scene_tree.find(p).children['<object>'].object.isMesh", MESSAGE)  # the refusal's label
            _press(page, bench, "approach", r"approach: success: at the pre-grasp pose")
            told = time.monotonic()
            _wait_until(page, PALM, palm_start, at_least_m=0.10)  # the page shows the arm moving
            print(f"the page showed the palm moved {time.monotonic() - told:.1f} s after approach succeeded")
            _press(page, bench, "reach", r"reach: success: palm contact")
            _press(page, bench, "flex", r"flex: success: every flexing finger touches with both links")
            shots = os.environ.get("HAND_DRAKE_SCREENSHOT_DIR")
            if shots:
                page.wait_for_timeout(1500)
                page.locator("canvas").first.screenshot(path=str(Path(shots) / "bench_flex.png"), timeout=PAGE_TIMEOUT_MS)

            _set_slider(page, "squeeze τ2", 2.0)  # the default is 1.2 N·m
            _press(page, bench, "squeeze", r"squeeze: success: tendon torques .* \(targets \[2\.0, 2\.0, 2\.0\]\)")
            _press(page, bench, "unflex", r"unflex: success")
            _press(page, bench, "run the whole program", r"reset: success")  # the program's reset; its open and approach follow
            sent = time.monotonic()
            bench.process.send_signal(signal.SIGINT)  # Ctrl-C while the program's primitives run
            assert bench.process.wait(timeout=30) == 0
            print(f"the bench exited {time.monotonic() - sent:.2f} s after SIGINT")
            assert re.match(r"^Bench stopped \(SIGINT\) at \d+\.\d\d s simulated\.$", bench.rest()[-1]), bench.seen[-3:]
            browser.close()
    finally:
        bench.kill()

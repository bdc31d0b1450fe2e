"""How far the bench's page lags the bench, in headless Chromium:
``python -m hand_drake.benchmarks.viewer_lag [--realtime-rate R] [--publish-period S] [--viewport 960x720] [--duration 60] [--json PATH]``.

Starts ``hand-drake bench`` (at ``--realtime-rate``, its viewer publishing every
``--publish-period``) and opens its page in Debian's headless Chromium
(:mod:`hand_drake.headless_chromium`: software GL, as on these machines) at ``--viewport``
pixels. It counts the Meshcat commands the page handles (wrapping the page's
``viewer.handle_command`` before the page's own script runs). Every 10 s it clicks "put the object back". The bench prints
each click's outcome, and shows it as a new label mesh in the viewer, so each click gives one
lag: the wall time from the bench printing the line to the page handling the label's
``set_object``.

Reported per 10 s check: the commands handled per wall second, the page's loads (it reloads
itself when its connection is re-made) and each lag so far. A page that keeps up shows lags
well under a second; one that cannot shows them growing check by check.

Needs the test extras (Playwright) and Debian's ``chromium`` (``apt-get install chromium``).
"""

from __future__ import annotations

import re
import statistics
import time

from hand_drake.benchmarks.common import benchmark_main, benchmark_parser, format_table, machine, machine_line, positive
from hand_drake.episode.bench_process import BenchProcess
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.headless_chromium import CHROMIUM, CHROMIUM_ARGS, chromium_available
from hand_drake.station.scenario import check_publish_period_s

CHECK_PERIOD_S = 10.0  # wall seconds between clicks
PUT_BACK = "put the object back"  # hand_drake/episode/bench.py
PAGE_TIMEOUT_MS = 300000  # a loaded host draws the first page slowly (software GL)
# Installed before the page's own script, so that every command is counted from the first:
# the page's ``var viewer = new MeshCat.Viewer(...)`` then assigns through this setter, which
# wraps the viewer's ``handle_command``. Its first label is the bench's opening one.
_COUNTER_JS = """(() => { window.__handled = 0; window.__labels = []; let wrapped;
    Object.defineProperty(window, 'viewer', { configurable: true, get: () => wrapped, set: (v) => {
        const handle = v.handle_command.bind(v);
        v.handle_command = (command) => {
            window.__handled++;
            if (command.type === 'set_object' && command.path.includes('bench/message')) window.__labels.push(Date.now() / 1000);
            return handle(command);
        };
        wrapped = v;
    } }); })();"""


def _viewport(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d+)x(\d+)", text)
    if not match or not (100 <= int(match.group(1)) <= 4000 and 100 <= int(match.group(2)) <= 4000):
        raise InputError(f"--viewport must be WIDTHxHEIGHT in pixels, each 100–4000, got {text!r}")
    return int(match.group(1)), int(match.group(2))


def run_benchmark(realtime_rate: float, publish_period_s: float | None, viewport: tuple[int, int],
                  duration_s: float) -> dict:
    from playwright.sync_api import sync_playwright

    args = ["--realtime-rate", repr(realtime_rate)]
    if publish_period_s is not None:
        args += ["--publish-period", repr(publish_period_s)]
    bench = BenchProcess(args)
    checks, printed = [], []
    try:
        url = bench.url_when_ready()
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": viewport[0], "height": viewport[1]})
            page.add_init_script(_COUNTER_JS)
            loads = []
            page.on("load", lambda _page: loads.append(time.time()))
            opened = time.time()
            page.goto(url)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene !== undefined",
                                   timeout=PAGE_TIMEOUT_MS)
            page.get_by_text("Open Controls").first.click(timeout=PAGE_TIMEOUT_MS)
            page_up_s = time.time() - opened
            button = page.locator("li.cr.function").filter(has_text=re.compile(rf"^{re.escape(PUT_BACK)}$")).first
            handled_before, checked_at = 0, time.time()
            end, next_click = time.time() + duration_s, time.time()
            while time.time() < end:
                taken = bench.next_line(0.5)
                if taken is not None and "object put back" in taken[1]:  # the bench's reply to the click
                    printed.append(taken[0])
                if time.time() < next_click:
                    continue
                next_click += CHECK_PERIOD_S
                button.click(timeout=PAGE_TIMEOUT_MS)
                handled, labels = page.evaluate("() => [window.__handled, window.__labels]")
                now = time.time()
                # The first label is the bench's opening one; each click adds one.
                lags = [label - said for said, label in zip(printed, labels[1:])]
                checks.append({"wall_s": now - opened, "handled_per_s": (handled - handled_before) / (now - checked_at),
                               "page_loads": len(loads), "lags_s": lags})
                handled_before, checked_at = handled, now
            browser.close()
    finally:
        bench.stop()
    lags = checks[-1]["lags_s"] if checks else []
    steady = [c["handled_per_s"] for c in checks[1:]]  # the first check includes the opening backlog
    return {"machine": machine(), "realtime_rate": realtime_rate, "publish_period_s": publish_period_s,
            "viewport": list(viewport), "duration_s": duration_s, "page_up_s": page_up_s, "checks": checks,
            "clicks_shown": len(lags), "last_lag_s": lags[-1] if lags else None,
            "median_lag_s": statistics.median(lags) if lags else None,
            "handled_per_s_median": statistics.median(steady) if steady else None}


def format_report(report: dict) -> str:
    rows = [(f"{c['wall_s']:.1f}", f"{c['handled_per_s']:.0f}", f"{c['page_loads']}",
             ", ".join(f"{lag:.1f}" for lag in c["lags_s"]) or "–") for c in report["checks"]]
    period = report["publish_period_s"]
    lines = [format_table(("wall s", "commands handled per s", "page loads", "lags so far (s)"), rows),
             f"bench at {report['realtime_rate']:g}× real time, viewer frames every "
             f"{'1/64 s (default)' if period is None else f'{period:g} s'}, page {report['viewport'][0]} × "
             f"{report['viewport'][1]}; page up after {report['page_up_s']:.1f} s; {report['clicks_shown']} clicks "
             "shown, median lag " + ("–" if report["median_lag_s"] is None else f"{report['median_lag_s']:.2f} s"),
             machine_line(report["machine"])]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("viewer_lag", __doc__)
    parser.add_argument("--realtime-rate", default="1", metavar="R", help="the bench's real-time rate (default 1)")
    parser.add_argument("--publish-period", default=None, metavar="S",
                        help="the viewer's frame period, simulated s (default: the bench's, 1/64 s)")
    parser.add_argument("--viewport", default="960x720", metavar="WxH", help="page size in pixels (default 960x720)")
    parser.add_argument("--duration", type=float, default=60.0, metavar="S",
                        help="wall seconds of clicks after the page is up (default 60)")

    def prepare(args):
        if not chromium_available():
            raise InputError("viewer_lag needs Debian's chromium (apt-get install chromium)")
        rate = require_finite_in_range("--realtime-rate", args.realtime_rate, 0.01, 100.0)
        period = None if args.publish_period is None else check_publish_period_s("--publish-period", args.publish_period)
        return rate, period, _viewport(args.viewport), positive("duration", args.duration)

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)


if __name__ == "__main__":
    raise SystemExit(main())

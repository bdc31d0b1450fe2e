"""The viewer-lag benchmark drives a real bench and a real headless Chromium and reports
well-formed figures (no timing assertions): every click it makes is answered by the bench
and shown by the page, whose lag it measures."""

import json

import pytest

from hand_drake.benchmarks.viewer_lag import main
from hand_drake.headless_chromium import chromium_available


@pytest.mark.slow
@pytest.mark.browser
@pytest.mark.skipif(not chromium_available(), reason="Debian chromium is not installed (apt-get install chromium)")
def test_a_short_run_measures_the_lag_of_each_click(tmp_path, capsys):
    path = tmp_path / "lag.json"
    # Light on the page (a quarter of real time, 16 frames per simulated second), so that it
    # keeps up beside the suite's other worker.
    assert main(["--duration", "25", "--realtime-rate", "0.25", "--publish-period", "0.0625",
                 "--viewport", "640x480", "--json", str(path)]) == 0
    assert "median lag" in capsys.readouterr().out
    report = json.loads(path.read_text())
    assert report["viewport"] == [640, 480] and report["publish_period_s"] == 0.0625
    checks = report["checks"]
    assert len(checks) >= 2 and all(c["handled_per_s"] > 0 for c in checks)
    assert report["clicks_shown"] >= 1, "a click's outcome reached the page"
    assert all(lag > 0 for lag in checks[-1]["lags_s"]), "the page shows an outcome after the bench prints it"


def test_bad_viewer_lag_arguments_exit_2(capsys):
    assert main(["--viewport", "big"]) == 2
    assert main(["--publish-period", "0"]) == 2
    assert main(["--duration", "0"]) == 2
    assert main(["--realtime-rate", "0"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 4

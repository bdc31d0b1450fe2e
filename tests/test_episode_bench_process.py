"""The bench as a child process (hand_drake/episode/bench_process.py), without a browser:
a bench refused at the command line ends at once, and waiting for its URL says so and what
it printed, instead of waiting out its timeout."""

import pytest

from hand_drake.episode.bench_process import BenchProcess, LineNotSeen

REFUSAL = "hand-drake bench: error: --realtime-rate must be in [0, 100], got -1"


def test_waiting_on_a_bench_that_exits_reports_its_exit_and_what_it_printed():
    bench = BenchProcess(["--realtime-rate", "-1"])
    with pytest.raises(LineNotSeen) as raised:
        bench.url_when_ready(timeout_s=300.0)
    assert "the bench ended (exit 2)" in str(raised.value)
    assert REFUSAL in str(raised.value)
    assert bench.rest() == [REFUSAL]
    bench.stop()  # an ended bench: nothing to stop, no error
    bench.kill()
    assert bench.process.returncode == 2

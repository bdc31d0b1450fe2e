"""``hand-drake bench`` run as a child process, for a program that drives it from outside
(the viewer-lag benchmark, the browser test): the lines it prints, each with the wall time
it came, waiting for a line, and stopping it as Ctrl-C does."""

from __future__ import annotations

import queue
import re
import signal
import subprocess
import sys
import threading
import time


class LineNotSeen(RuntimeError):
    """:meth:`BenchProcess.wait_for` did not see its line."""


def _ignore_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class BenchProcess:
    """``python -m hand_drake.cli bench *args`` with its stdout and stderr read line by line.

    ``ignore_sigint``: the child starts with SIGINT ignored (as a job started in the
    background does), so only the bench's own handler can make it stop on one.
    """

    def __init__(self, args=(), *, cwd=None, ignore_sigint: bool = False):
        command = [sys.executable, "-m", "hand_drake.cli", "bench", *args]
        self.process = subprocess.Popen(command, cwd=cwd, text=True, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, preexec_fn=_ignore_sigint if ignore_sigint else None)
        self._lines = queue.Queue()  # (wall time s since the epoch, line)
        self.seen = []  # every line taken so far, in order
        self._output_ended = threading.Event()  # set once every line is in the queue
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.process.stdout:
            self._lines.put((time.time(), line.rstrip("\n")))
        self._output_ended.set()

    def next_line(self, timeout_s: float) -> tuple[float, str] | None:
        """The next line printed and the wall time it came (s since the epoch), or None
        after ``timeout_s`` without one."""
        try:
            at, line = self._lines.get(timeout=timeout_s)
        except queue.Empty:
            return None
        self.seen.append(line)
        return at, line

    def wait_for(self, pattern: str, timeout_s: float = 300.0, tolerate: str | None = None) -> str:
        """The first line matching ``pattern``. LineNotSeen on a refusal or failure line
        first (unless it matches ``tolerate``), when the process ends, or after
        ``timeout_s`` of waiting."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            taken = self.next_line(1.0)
            if taken is None:
                if self._output_ended.is_set() and self._lines.empty() and self.process.poll() is not None:
                    raise LineNotSeen(f"no line matching {pattern!r}: the bench ended (exit {self.process.returncode}); "
                                      f"it printed: {self.seen}")
                continue
            line = taken[1]
            if re.search(pattern, line):
                return line
            if ("refused:" in line or ": failure:" in line) and not (tolerate and re.search(tolerate, line)):
                raise LineNotSeen(f"waiting for {pattern!r}, the bench printed: {line}")
        raise LineNotSeen(f"no line matching {pattern!r} within {timeout_s:g} s; the bench printed: {self.seen}")

    def url_when_ready(self, timeout_s: float = 300.0) -> str:
        """The Meshcat URL the bench printed, once it says it is ready for clicks."""
        url = re.match(r"Meshcat: (\S+)", self.wait_for(r"^Meshcat: ", timeout_s)).group(1)
        self.wait_for(r"^Bench ready", timeout_s)
        return url

    def rest(self) -> list:
        """Every line taken, with those still coming until the output has been quiet 2 s."""
        while self.next_line(2.0) is not None:
            pass
        return self.seen

    def stop(self, timeout_s: float = 30.0):
        """Ctrl-C (SIGINT), then a kill if the bench has not ended within ``timeout_s``."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.kill()

    def kill(self):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()

"""Who can reach the viewer: every CLI's Meshcat listens on localhost only unless ``--host``
says otherwise (issue 14, item 5). Checked on the real server: the kernel's table of
listening TCP sockets (``/proc/net/tcp``, ``/proc/net/tcp6``) and a connection attempt
through this machine's non-loopback address."""

import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from hand_drake.visualization import is_loopback_host, start_meshcat

ROOT = Path(__file__).resolve().parents[1]
LISTEN = "0A"  # TCP_LISTEN in /proc/net/tcp's "st" column

pytestmark = pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="needs Linux's /proc/net/tcp")


def _hex_to_address(text: str) -> str:
    raw = bytes.fromhex(text)
    if len(raw) == 4:
        return socket.inet_ntop(socket.AF_INET, raw[::-1])
    # /proc/net/tcp6 writes the address as four host-order 32-bit words.
    words = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
    return socket.inet_ntop(socket.AF_INET6, words)


def listening_addresses(port: int) -> set:
    """The local addresses of every socket listening on TCP ``port``, from the kernel."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not Path(table).exists():
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            address, port_hex = fields[1].split(":")
            if int(port_hex, 16) == port and fields[3] == LISTEN:
                found.add(_hex_to_address(address))
    return found


def non_loopback_address():
    """An IPv4 address of this machine that is not loopback (from the kernel's local routes), or None."""
    lines = Path("/proc/net/fib_trie").read_text().splitlines() if Path("/proc/net/fib_trie").exists() else []
    for previous, line in zip(lines, lines[1:]):
        if "/32 host LOCAL" in line:
            address = previous.strip().removeprefix("|-- ")
            if not is_loopback_host(address):
                return address
    return None


def connects(address: str, port: int) -> bool:
    try:
        with socket.create_connection((address, port), timeout=2.0):
            return True
    except OSError:
        return False


def test_start_meshcat_listens_on_loopback_only():
    meshcat = start_meshcat()
    port = meshcat.port()
    assert meshcat.web_url() == f"http://localhost:{port}"
    addresses = listening_addresses(port)
    assert addresses and all(is_loopback_host(a) for a in addresses), addresses
    assert connects("127.0.0.1", port)
    other = non_loopback_address()
    if other is not None:
        assert not connects(other, port), f"reached the viewer through {other}"


@pytest.fixture
def live_cli():
    """Starts ``hand-drake arm`` live (a 50 ms move, then it keeps serving) with extra
    arguments; yields (port, process); stops it afterwards."""
    started = []

    def start(*extra):
        process = subprocess.Popen(
            [sys.executable, "-m", "hand_drake.cli", "arm", "--duration", "0.05", "--linger", "120", *extra],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        started.append(process)
        for line in process.stdout:
            match = re.match(r"Meshcat: http://\S+:(\d+)$", line.strip())
            if match:
                return int(match.group(1)), process
        raise AssertionError(f"no Meshcat URL printed; stderr: {process.stderr.read()}")

    yield start
    for process in started:
        process.kill()
        process.wait(timeout=30)


def test_the_cli_serves_on_localhost_by_default_without_a_warning(live_cli):
    port, process = live_cli()
    addresses = listening_addresses(port)
    assert addresses == {"127.0.0.1"}, addresses
    other = non_loopback_address()
    if other is not None:
        assert not connects(other, port)
    process.kill()
    assert "warning" not in process.stderr.read()


def test_host_serves_every_interface_with_a_one_line_warning(live_cli):
    port, process = live_cli("--host", "0.0.0.0")
    assert listening_addresses(port) == {"0.0.0.0"}
    other = non_loopback_address()
    if other is not None:
        assert connects(other, port)
    process.kill()
    stderr = process.stderr.read()
    assert stderr.count("\n") == 1, stderr
    assert re.match(r"hand-drake arm: warning: Meshcat serves on '0\.0\.0\.0' \(port \d+\), not only on this machine",
                    stderr), stderr

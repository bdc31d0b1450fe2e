"""Debian's headless Chromium as the project drives it through Playwright (the viewer tests
and the ``viewer_lag`` benchmark).

``executable_path`` is Debian's ``chromium`` (never ``playwright install``: nothing is
downloaded). Flags: no sandbox (CI runs as root), software GL (SwiftShader: these machines
have no GPU), and no background networking (the machine's network is closed).
"""

from __future__ import annotations

import shutil

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
    "--no-first-run", "--disable-background-networking", "--disable-component-update",
    "--disable-sync",
]


def chromium_available() -> bool:
    return shutil.which("chromium") is not None

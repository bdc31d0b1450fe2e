"""Output files that are either written whole or not at all."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

from hand_drake.errors import InputError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path, data: bytes) -> Path:
    """Writes ``data`` to ``path`` through a temporary file in the same directory and a
    rename, so a reader never sees a half-written file. Creates parent directories."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes the file private (0600)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path, text: str) -> Path:
    """:func:`atomic_write_bytes` of ``text`` encoded as UTF-8."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _finite_or_none(x):
    if isinstance(x, float) and not math.isfinite(x):
        raise ValueError(f"report value {x!r} is not finite")
    return x


def write_json_report(path, report: dict) -> Path:
    """Writes ``report`` as indented JSON, atomically. Refuses NaN/inf (a report with a
    NaN is a bug to surface, not to write)."""
    text = json.dumps(report, indent=2, sort_keys=False, allow_nan=False, default=_to_jsonable)
    return atomic_write_text(path, text + "\n")


def _to_jsonable(obj):
    import numpy as np

    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot write {type(obj).__name__} to a JSON report")


def check_output_path(name: str, path, suffixes) -> Path:
    """Validates an output path argument before any work starts (so that a bad path is
    reported at once, not after a simulation). Raises InputError naming ``name``."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{name} must end in {' or '.join(suffixes)}, got {str(path)!r}")
    if path.exists() and path.is_dir():
        raise InputError(f"{name} {str(path)!r} is a directory")
    parent = path.parent if str(path.parent) else Path(".")
    existing = parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK):
        raise InputError(f"{name}: cannot write under {str(existing)!r}")
    return path

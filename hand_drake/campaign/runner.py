"""Runs a campaign's trials on a local pool or a Dask cluster and writes their rows.

Each trial runs in its own process (:func:`hand_drake.campaign.trial.run_trial_subprocess`),
started by a local thread pool of ``workers`` threads, or by the workers of a Dask
cluster given by its scheduler address (``dask.distributed.Client(address)``; the workers
need hand_drake importable). Rows are appended to the CSV as trials finish (one line,
flushed and fsynced, so an interrupted campaign keeps every finished row); ``resume``
skips the trials already in the file, after dropping a line cut short by a crash. When
all trials are done the file is rewritten in trial order, so two runs with the same seed
give byte-identical files, however many workers ran them and whether or not they were
interrupted. A sidecar ``<out>.meta.json`` records the campaign's seed, size and a digest
of its scenario; resuming with different ones is refused. Wall-clock timings go to
``<out stem>.timing.csv``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import sys
import threading
import uuid
from dataclasses import dataclass
from pathlib import Path

from hand_drake.campaign.sampling import sample_trials
from hand_drake.campaign.trial import (ROW_FIELDS, TIMING_FIELDS, failed_row, run_trial_subprocess,
                                       stop_running_trials)
from hand_drake.errors import InputError
from hand_drake.io import atomic_write_text

META_FORMAT = 1
MAX_TRIALS = 1_000_000
MAX_WORKERS = 256
DASK_CONNECT_TIMEOUT_S = 20.0


@dataclass
class CampaignResult:
    """``rows``: every row in the CSV (as read back: strings); ``ran``: trials run now;
    ``skipped``: trials already done before (``resume``); ``interrupted``: stopped by
    Ctrl-C before all trials were done."""

    out_path: Path
    rows: list
    ran: int
    skipped: int
    interrupted: bool

    @property
    def complete(self) -> bool:
        return not self.interrupted


def meta_path(out: Path) -> Path:
    out = Path(out)
    return out.with_name(out.name + ".meta.json")


def timing_path(out: Path) -> Path:
    out = Path(out)
    return out.with_name(out.stem + ".timing.csv")


def scenario_digest(scenario_data: dict) -> str:
    return hashlib.sha256(json.dumps(scenario_data, sort_keys=True).encode()).hexdigest()[:16]


def _format(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)  # round-trips exactly
    return str(value)


def _csv_text(fields, records) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(fields)
    for r in records:
        writer.writerow([r.get(k, "") for k in fields])
    return buffer.getvalue()


def read_rows(path, fields, *, num_trials: int | None = None) -> list:
    """The complete rows of a campaign CSV (dicts of strings), first row per trial only.

    A last line without its newline (the campaign was killed while writing it) and any
    line with the wrong number of columns are dropped. InputError if the header is not
    ``fields``."""
    path = Path(path)
    if not path.is_file():
        return []
    text = path.read_text(encoding="utf-8")
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
    try:
        records = list(csv.reader(io.StringIO(text)))
    except csv.Error:
        records = []
    if not records:
        return []
    if tuple(records[0]) != tuple(fields):
        raise InputError(f"{str(path)!r} does not have the columns of a hand_drake campaign file")
    rows, seen = [], set()
    for record in records[1:]:
        if len(record) != len(fields):
            continue
        row = dict(zip(fields, record))
        try:
            trial = int(row["trial"])
        except ValueError:
            continue
        if trial in seen or trial < 0 or (num_trials is not None and trial >= num_trials):
            continue
        seen.add(trial)
        rows.append(row)
    return rows


class _AppendingCsv:
    """A CSV file that rows are appended to, each flushed to disk at once."""

    def __init__(self, path: Path, fields):
        self.path, self.fields = path, list(fields)
        self.file = path.open("a", newline="", encoding="utf-8")
        self.writer = csv.writer(self.file, lineterminator="\n")

    def append(self, record: dict):
        self.writer.writerow([_format(record.get(k)) for k in self.fields])
        self.file.flush()
        os.fsync(self.file.fileno())

    def close(self):
        self.file.close()


def _describe_meta_difference(old: dict, new: dict) -> str:
    parts = []
    for key, what in (("seed", "seed"), ("trials", "num_trials")):
        if old.get(key) != new.get(key):
            parts.append(f"{what} {old.get(key)!r} (now {new.get(key)!r})")
    if old.get("scenario_sha256") != new.get("scenario_sha256"):
        parts.append("a different scenario")
    return ", ".join(parts) or "a different format"


def _prepare_files(out: Path, meta: dict, resume: bool, num_trials: int) -> list:
    """Checks ``resume`` against the files and leaves a clean CSV (header + complete
    rows) and timing file; returns the rows already done."""
    meta_file, timing_file = meta_path(out), timing_path(out)
    if resume:
        if not meta_file.is_file():
            raise InputError(f"resume: there is no campaign to resume at {str(out)!r} (no {meta_file.name})")
        try:
            old = json.loads(meta_file.read_text(encoding="utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise InputError(f"resume: {str(meta_file)!r} is not a hand_drake campaign record") from None
        if old != meta:
            raise InputError(f"resume: {str(out)!r} was started with {_describe_meta_difference(old, meta)}; "
                             "resume it with the same seed, num_trials and scenario")
        rows = read_rows(out, ROW_FIELDS, num_trials=num_trials)
        done = {r["trial"] for r in rows}
        timings = [t for t in read_rows(timing_file, TIMING_FIELDS) if t["trial"] in done] \
            if timing_file.is_file() else []
    else:
        for path in (out, meta_file):
            if path.exists():
                raise InputError(f"out_path {str(out)!r}: {path.name} exists (an earlier campaign); pass resume=True "
                                 "to continue it, or choose another path")
        rows, timings = [], []
        atomic_write_text(meta_file, json.dumps(meta, sort_keys=True) + "\n")
    atomic_write_text(out, _csv_text(ROW_FIELDS, rows))
    atomic_write_text(timing_file, _csv_text(TIMING_FIELDS, timings))
    return rows


def _rewrite_sorted(path: Path, fields, num_trials: int) -> list:
    rows = sorted(read_rows(path, fields, num_trials=num_trials), key=lambda r: int(r["trial"]))
    atomic_write_text(path, _csv_text(fields, rows))
    return rows


def run_campaign(scenario_data: dict, campaign, *, num_trials: int, seed: int, out_path,
                 workers: int = 1, dask_address: str | None = None, resume: bool = False,
                 progress: bool = True) -> CampaignResult:
    """Runs ``num_trials`` trials sampled from ``campaign`` (a CampaignConfig) with the
    campaign ``seed``, writing rows to ``out_path`` (CSV).

    ``scenario_data`` is the plain-data scenario each trial starts from
    (:func:`hand_drake.station.typed_yaml.to_data`). A local pool of ``workers`` threads
    runs the trial processes, unless ``dask_address`` names a Dask scheduler. Ctrl-C
    (KeyboardInterrupt) stops the running trials and returns with ``interrupted`` set;
    the rows finished so far stay in the file.
    """
    for name, value, high in (("num_trials", num_trials, MAX_TRIALS), ("workers", workers, MAX_WORKERS)):
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= high:
            raise InputError(f"{name} must be an integer in [1, {high}], got {value!r}")
    out = Path(out_path)
    meta = {"format": META_FORMAT, "seed": seed, "trials": num_trials,
            "scenario_sha256": scenario_digest(scenario_data)}
    trials = sample_trials(campaign, seed, num_trials)
    executor = _DaskExecutor(dask_address) if dask_address is not None else _LocalExecutor(workers)
    with executor:
        done_rows = _prepare_files(out, meta, resume, num_trials)
        done = {int(r["trial"]) for r in done_rows}
        todo = [p for p in trials if p.trial not in done]
        rows_file = _AppendingCsv(out, ROW_FIELDS)
        timing_file = _AppendingCsv(timing_path(out), TIMING_FIELDS)
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=num_trials, initial=len(done), unit="trial", desc="campaign", file=sys.stderr)
        ran, interrupted = 0, False
        counts = {"ok": sum(1 for r in done_rows if r["success"] == "True")}
        counts["failed"] = len(done_rows) - counts["ok"]
        try:
            for result in executor.run(scenario_data, todo, campaign.trial_timeout_s):
                rows_file.append(result["row"])
                timing_file.append(result["timing"])
                ran += 1
                counts["ok" if result["row"]["success"] is True else "failed"] += 1
                if bar is not None:
                    bar.set_postfix(counts, refresh=False)
                    bar.update(1)
        except KeyboardInterrupt:
            interrupted = True
            executor.stop()
        finally:
            rows_file.close()
            timing_file.close()
            if bar is not None:
                bar.close()
    if interrupted:
        rows = read_rows(out, ROW_FIELDS, num_trials=num_trials)
    else:
        rows = _rewrite_sorted(out, ROW_FIELDS, num_trials)
        _rewrite_sorted(timing_path(out), TIMING_FIELDS, num_trials)
    return CampaignResult(out, rows, ran=ran, skipped=len(done), interrupted=interrupted)


def _error_result(scenario_data, params, error: BaseException) -> dict:
    message = " ".join(str(error).split())
    row = failed_row(scenario_data, params, "error", f"{type(error).__name__}: {message}")
    return {"row": row, "timing": {"trial": params.trial}}


class _LocalExecutor:
    """A thread pool whose threads each wait on one trial process at a time."""

    def __init__(self, workers: int):
        self.workers = workers
        self._stopping = threading.Event()

    def __enter__(self):
        from concurrent.futures import ThreadPoolExecutor

        self._pool = ThreadPoolExecutor(max_workers=self.workers, thread_name_prefix="hand-drake-trial")
        return self

    def run(self, scenario_data, todo, timeout_s):
        """Yields trial results as they complete."""
        from concurrent.futures import as_completed

        futures = {self._pool.submit(run_trial_subprocess, scenario_data, p.as_dict(), timeout_s,
                                     stop_event=self._stopping): p for p in todo}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as e:  # noqa: BLE001 - e.g. the process could not start
                yield _error_result(scenario_data, futures[future], e)

    def stop(self):
        self._stopping.set()
        stop_running_trials()

    def __exit__(self, *exc):
        if exc[0] is not None:
            self.stop()
        self._pool.shutdown(wait=True, cancel_futures=True)
        return False


class _DaskExecutor:
    """The workers of a Dask cluster, by scheduler address. Each task runs one trial
    process on a worker; an interrupted campaign cancels the tasks not yet started (the
    running ones finish on their workers and are not recorded)."""

    def __init__(self, address: str):
        self.address = address

    def __enter__(self):
        from dask.distributed import Client

        try:
            self._client = Client(self.address, timeout=f"{DASK_CONNECT_TIMEOUT_S:g}s")
        except (OSError, TimeoutError, ValueError) as e:
            first = (str(e).strip().splitlines() or [type(e).__name__])[0]
            raise InputError(f"dask_address: cannot reach a Dask scheduler at {self.address!r}: {first}") from None
        self._futures = []
        return self

    def run(self, scenario_data, todo, timeout_s):
        from dask.distributed import as_completed

        token = uuid.uuid4().hex[:8]
        params_of = {}
        for p in todo:
            future = self._client.submit(run_trial_subprocess, scenario_data, p.as_dict(), timeout_s,
                                         key=f"hand-drake-trial-{token}-{p.trial}", pure=False)
            params_of[future.key] = p
            self._futures.append(future)
        for future in as_completed(self._futures):
            try:
                yield future.result()
            except Exception as e:  # noqa: BLE001 - e.g. the worker died
                yield _error_result(scenario_data, params_of[future.key], e)

    def stop(self):
        self._client.cancel(self._futures)

    def __exit__(self, *exc):
        try:
            if self._futures:
                self._client.cancel(self._futures)
        finally:
            self._client.close()
        return False

"""Running a sweep's cells on Dask's distributed scheduler, resumably.

* **Cluster.** By default an embedded ``dask.distributed.LocalCluster``: one worker process
  per core, one thread each, bound to 127.0.0.1, no dashboard; its processes are ended by their
  ids when the sweep ends. ``scheduler="tcp://host:8786"`` (or ``DASK_SCHEDULER_ADDRESS``)
  uses an existing cluster instead, whose workers need only this package installed.
* **Batching.** Cells are grouped into tasks of about :data:`TASK_SECONDS` of estimated work
  each (and at least four tasks per worker), so Dask's per-task overhead (~1 ms) stays far
  under 5 %.
* **Durability.** Each finished cell is written at once to ``DIR/cells/<key>.json`` by a
  temporary file and a rename: an interrupted sweep (Ctrl-C, SIGTERM, a killed worker) loses
  no finished cell and leaves no partial row. Rerunning the same sweep into ``DIR`` runs only
  the cells whose file is missing. The tables ``results.parquet`` and ``results.csv`` are
  rebuilt from those files at the end (and on interruption).
* **Failures.** A cell that diverges or raises is a row with its status and reason; a worker
  that dies has its tasks rescheduled by Dask on another worker.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import signal
import socket
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..outputs import write_text_atomic
from .spec import Cell, SweepError, SweepSpec, expand_cells, load_sweep
from .table import read_rows, write_tables

__all__ = ["SweepResult", "run_cells", "run_sweep"]

#: Target estimated seconds of work per Dask task.
TASK_SECONDS = 0.5
#: Estimated cost of one control period on the Python engine [s] (for batching only).
STEP_SECONDS = 1.6e-4


@dataclass
class SweepResult:
    """What a sweep did.

    Attributes:
        out_dir: The sweep's folder.
        total: Cells in the sweep.
        ran: Cells run now.
        skipped: Cells already done in an earlier run into the same folder.
        diverged: Cells whose status is not ``ok`` (over all cells).
        rows: One dict per cell, in cell order.
    """

    out_dir: Path
    total: int
    ran: int
    skipped: int
    diverged: int
    rows: list[dict]


# --------------------------------------------------------------------------- on the worker
def _translate(raw: Any, roots: tuple[str, str]) -> Any:
    """Point paths inside the driver's package data at this machine's package data."""
    old, new = roots
    if old == new:
        return raw
    if isinstance(raw, dict):
        return {k: _translate(v, roots) for k, v in raw.items()}
    if isinstance(raw, list):
        return [_translate(v, roots) for v in raw]
    if isinstance(raw, str) and raw.startswith(old):
        return new + raw[len(old) :]
    return raw


def run_cells(cells: list[dict], data_root: str, keep_dir: str | None = None) -> list[dict]:
    """Run cells one after another (a Dask task); every cell returns a row, never raises.

    Args:
        cells: ``{"index", "key", "raw", "name"}`` per cell.
        data_root: The driver's package-data folder (paths under it are translated).
        keep_dir: Write each cell's usual run folder under this folder.
    """
    from ..config import build_experiment, config_to_yaml, validate_config
    from ..exceptions import ImpedanceLabError
    from ..metrics import compute_metrics
    from ..outputs import write_run
    from ..resources import data_root as local_root

    roots = (data_root, str(local_root()))
    worker = f"{socket.gethostname()}:{os.getpid()}"
    rows = []
    for cell in cells:
        start = time.perf_counter()
        row: dict[str, Any] = {"cell": cell["index"], "key": cell["key"]}
        try:
            cfg = validate_config(_translate(cell["raw"], roots), cell["name"])
            result = build_experiment(cfg, cell["name"]).run()
            metrics = compute_metrics(result)
            row.update(metrics.as_dict())
            if keep_dir is not None:
                dest = Path(keep_dir) / f"{cell['index']:05d}-{cell['key'][:8]}"
                write_run(dest, result, metrics, config_to_yaml(cfg), plot=False)
        except ImpedanceLabError as exc:
            row.update(status="error", reason=" ".join(str(exc).split()))
        except Exception as exc:  # a bug or a plug-in's own failure: the sweep goes on
            row.update(status="error", reason=f"{type(exc).__name__}: {' '.join(str(exc).split())}")
        row["wall_s"] = time.perf_counter() - start
        row["worker"] = worker
        rows.append(row)
    return rows


# --------------------------------------------------------------------------- on the driver
def _estimate_seconds(cell: Cell) -> float:
    sim = cell.raw.get("simulation", {})
    steps = cell.raw.get("task", {}).get("duration", 1.0) / sim.get("dt", 1e-3)
    return steps * sim.get("substeps", 1) * STEP_SECONDS


def _batches(cells: list[Cell], workers: int) -> list[list[Cell]]:
    if not cells:
        return []
    per_cell = max(sum(_estimate_seconds(c) for c in cells) / len(cells), 1e-6)
    size = max(1, math.ceil(TASK_SECONDS / per_cell))
    size = min(size, max(1, math.ceil(len(cells) / (4 * max(workers, 1)))))
    return [cells[i : i + size] for i in range(0, len(cells), size)]


class _Progress:
    """A live bar on a terminal (tqdm), else a plain line every 10 %."""

    def __init__(self, total: int, done: int, diverged: int, enabled: bool, out=sys.stderr):
        self.total, self.done, self.diverged = total, done, diverged
        self.start_done = done
        self.enabled, self.out = enabled, out
        self.t0 = time.monotonic()
        self.next_tenth = (10 * done // max(total, 1) + 1) if total else 11
        self.bar = None
        if enabled and getattr(out, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=done, unit="cell", file=out, dynamic_ncols=True)
            self.bar.set_postfix(diverged=diverged)

    def update(self, rows: list[dict]) -> None:
        self.done += len(rows)
        self.diverged += sum(1 for r in rows if r.get("status") != "ok")
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.update(len(rows))
            self.bar.set_postfix(diverged=self.diverged)
            return
        if self.total and self.done * 10 >= self.next_tenth * self.total:
            rate = (self.done - self.start_done) / max(time.monotonic() - self.t0, 1e-9)
            eta = (self.total - self.done) / rate if rate > 0 else float("inf")
            print(
                f"sweep: {self.done}/{self.total} cells ({100 * self.done // self.total} %), "
                f"{self.diverged} not ok, {rate:.2f} cells/s, ETA {eta:.0f} s",
                file=self.out,
                flush=True,
            )
            self.next_tenth = 10 * self.done // self.total + 1

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None):
    """A Dask client: on ``scheduler`` if given, else on a LocalCluster it ends afterwards."""
    from dask.distributed import Client, LocalCluster

    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    if address:
        try:
            client = Client(address, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        worker_dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    pids: list[int] = []
    try:
        pids = list(client.run(os.getpid).values())
        pids += [w.process.pid for w in cluster.workers.values() if getattr(w, "process", None)]
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close()
        with contextlib.suppress(Exception):
            cluster.close(timeout=10)
        for pid in pids:  # whatever outlived close() is ended by its id
            if pid is None:
                continue
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)


def _write_cell(cells_dir: Path, row: dict) -> None:
    write_text_atomic(cells_dir / f"{row['key']}.json", json.dumps(row, default=str) + "\n")


def _check_folder(out: Path, spec_text: str) -> None:
    existing = out / "sweep.yaml"
    if existing.is_file():
        old = yaml.safe_load(existing.read_text(encoding="utf-8")) or {}
        new = yaml.safe_load(spec_text)
        if old.get("sweep") != new.get("sweep"):
            raise SweepError(
                f"{out} holds another sweep (its sweep.yaml differs); choose another --out"
            )
    elif out.exists() and any(p.name != "cells" for p in out.iterdir()):
        raise SweepError(f"{out} exists and is not a sweep folder; choose another --out")


def run_sweep(
    sweep: str | Path | SweepSpec,
    out: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    keep_runs: bool = False,
    base_dir: str | Path | None = None,
    announce: Callable[[str], None] | None = None,
) -> SweepResult:
    """Run every cell of a sweep not already in ``out``; write the tables.

    Args:
        sweep: A sweep file, a shipped study's name, or a :class:`SweepSpec`.
        out: The sweep's folder (created; reused to resume the same sweep).
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        progress: Show progress on stderr.
        keep_runs: Also write each cell's run folder under ``out/runs/``.
        base_dir: Folder relative config paths are resolved against (for a SweepSpec).
        announce: Called with one-line messages (default print to stderr when ``progress``).

    Raises:
        SweepError: An invalid sweep file or cell (nothing has run), or an unusable folder.
    """
    from ..resources import data_root

    say = announce or (
        (lambda m: print(m, file=sys.stderr, flush=True)) if progress else (lambda m: None)
    )
    if isinstance(sweep, SweepSpec):
        spec, folder = sweep, Path(base_dir or ".")
    else:
        spec, folder = load_sweep(sweep)
    cells = expand_cells(spec, folder)
    out = Path(out)
    resolved = {
        "sweep": spec.model_dump(mode="json"),
        "cells": len(cells),
        "axes": ["config", *_swept_keys(spec), "repeat"],
    }
    spec_text = yaml.safe_dump(resolved, sort_keys=False)
    _check_folder(out, spec_text)
    cells_dir = out / "cells"
    cells_dir.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "sweep.yaml", spec_text)

    done = {p.stem for p in cells_dir.glob("*.json")}
    pending = [c for c in cells if c.key not in done]
    skipped = len(cells) - len(pending)
    if skipped:
        say(f"sweep: {skipped} of {len(cells)} cells already done in {out}; running {len(pending)}")
    previous = read_rows(cells_dir, [c for c in cells if c.key in done])
    bar = _Progress(
        len(cells), skipped, sum(1 for r in previous if r.get("status") != "ok"), progress
    )
    ran = 0
    try:
        if pending:
            ran = _run_pending(
                pending, cells_dir, workers, scheduler, keep_runs, out, bar, str(data_root())
            )
    finally:
        bar.close()
        rows = write_tables(out, cells, spec)
    diverged = sum(1 for r in rows if r.get("status") != "ok")
    return SweepResult(out, len(cells), ran, skipped, diverged, rows)


def _swept_keys(spec: SweepSpec) -> list[str]:
    return [*spec.grid, *spec.zip, *spec.random.keys]


def _run_pending(pending, cells_dir, workers, scheduler, keep_runs, out, bar, root) -> int:
    from dask.distributed import as_completed

    keep_dir = str((out / "runs").resolve()) if keep_runs else None
    ran = 0
    with _client(workers, scheduler) as client:
        n_workers = max(len(client.scheduler_info(n_workers=-1).get("workers", {})), 1)
        futures = {}
        for batch in _batches(pending, workers or n_workers):
            payload = [
                {"index": c.index, "key": c.key, "raw": c.raw, "name": c.config} for c in batch
            ]
            future = client.submit(run_cells, payload, root, keep_dir, pure=False, retries=2)
            futures[future] = batch
        try:
            for future in as_completed(futures):
                try:
                    rows = future.result()
                except Exception as exc:  # the task failed even after retries (workers died)
                    reason = f"task failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
                    rows = [
                        {"cell": c.index, "key": c.key, "status": "error", "reason": reason}
                        for c in futures[future]
                    ]
                for row in rows:
                    _write_cell(cells_dir, row)
                ran += len(rows)
                bar.update(rows)
        finally:
            for future in futures:
                future.cancel()
    return ran

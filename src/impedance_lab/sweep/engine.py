"""Running a sweep's cells on Dask's distributed scheduler, resumably.

* **Cluster.** By default an embedded ``dask.distributed.LocalCluster``: one worker process
  per core, one thread each, bound to 127.0.0.1, no dashboard; its processes are ended by their
  ids when the sweep ends. ``scheduler="tcp://host:8786"`` (or ``DASK_SCHEDULER_ADDRESS``)
  uses an existing cluster instead, whose workers need only this package installed.
* **Batching.** Cells are grouped into tasks of about :data:`TASK_SECONDS` of estimated work
  each (and at least four tasks per worker thread), so Dask's per-task overhead (~1 ms) stays
  far under 5 %. A task is a batch: its cells are built one by one and their compiled loops
  run together on C++ threads without the GIL (:func:`~.worker.run_cells`), one per core given
  to the worker (:func:`~.cluster.task_threads`: ``--workers 1`` on a 2-core machine is one
  process running two loops at once). Each cell's row equals its single run's bit for bit.
* **Durability.** Each finished cell is written at once to ``DIR/cells/<key>.json`` by a
  temporary file and a rename: an interrupted sweep (Ctrl-C, SIGTERM, a killed worker) loses
  no finished cell and leaves no partial row. Rerunning the same sweep into ``DIR`` runs only
  the cells whose file is missing. The tables ``results.parquet`` and ``results.csv`` are
  rebuilt from those files at the end (and on interruption).
  A damaged cell file (truncated, empty, not a row) is named in a warning and its cell runs
  again; a damaged ``sweep.yaml`` is refused naming the file. With ``--keep-runs`` a cell's run
  folder is written before its row: a folder left without a row (an interruption between the
  two) is replaced when the cell runs again, so every resumed cell ends as one row and one
  folder.
* **Before anything is written.** The sweep's size is counted from its lists' lengths (more
  than ``max_cells`` is refused with the count and an estimated time), its cells are validated,
  the scheduler address is checked and the cluster must answer; only then is the folder
  created and locked (``DIR/.lock``: a second sweep into the same folder at once is refused).
* **Failures.** A cell that diverges or raises is a row with its status and reason; a worker
  that dies has its tasks rescheduled by Dask on another worker.
"""

from __future__ import annotations

import contextlib
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..exceptions import SweepBusy, SweepTooLarge
from ..outputs import write_text_atomic
from ..progress import Progress
from .cluster import (  # noqa: F401  (re-exported: tune, tests)
    CONNECT_TIMEOUT,
    SCHEMES,
    _client,
    _probe,
    _scheduler_address,
    _sigint_ignored,
    check_address,
    task_threads,
)
from .folder import _check_folder, _finished, _holder, _locked, _write_cell
from .guard import require_main_guard, unguarded  # noqa: F401
from .spec import (
    STEP_SECONDS,
    Cell,
    SweepSpec,
    count_cells,
    deduplicate,
    estimate_cell_seconds,
    expand_cells,
    load_sweep,
    unseeded,
)
from .table import read_rows, write_tables
from .worker import _clear_stale, _translate, run_cells  # noqa: F401

__all__ = [
    "MAX_CELLS",
    "SweepResult",
    "check_address",
    "require_main_guard",
    "run_cells",
    "run_sweep",
]

#: Target estimated seconds of work per Dask task.
TASK_SECONDS = 0.5
#: Default largest sweep accepted (``--max-cells``) [cells].
MAX_CELLS = 1_000_000

_ = STEP_SECONDS  # re-exported for callers that batch by it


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


# --------------------------------------------------------------------------- on the driver
def _estimate_seconds(cell: Cell) -> float:
    return estimate_cell_seconds(cell.raw)


def _batches(cells: list[Cell], workers: int) -> list[list[Cell]]:
    if not cells:
        return []
    per_cell = max(sum(_estimate_seconds(c) for c in cells) / len(cells), 1e-6)
    size = max(1, math.ceil(TASK_SECONDS / per_cell))
    size = min(size, max(1, math.ceil(len(cells) / (4 * max(workers, 1)))))
    return [cells[i : i + size] for i in range(0, len(cells), size)]


class _Progress(Progress):
    """The sweep's progress: cells, and how many were not ok."""

    def __init__(self, total: int, done: int, diverged: int, enabled: bool, out=sys.stderr):
        super().__init__(total, done, enabled, "cell", out, diverged=diverged)
        self.diverged = diverged

    def update(self, rows: list[dict]) -> None:
        self.diverged += sum(1 for r in rows if r.get("status") != "ok")
        self.advance(len(rows), self._line, diverged=self.diverged)

    def _line(self, p: Progress) -> str:
        rate = p.rate
        eta = (p.total - p.done) / rate if rate > 0 else float("inf")
        return (
            f"sweep: {p.done}/{p.total} cells ({100 * p.done // p.total} %), "
            f"{self.diverged} not ok, {rate:.2f} cells/s, ETA {eta:.0f} s"
        )


def _stem(sweep: str | Path | SweepSpec) -> str:
    if isinstance(sweep, SweepSpec):
        return "sweep"
    name = Path(str(sweep)).name
    return name.rsplit(".", 1)[0] if name.endswith((".yaml", ".yml")) else name


def run_sweep(
    sweep: str | Path | SweepSpec,
    out: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    keep_runs: bool = False,
    base_dir: str | Path | None = None,
    announce: Callable[[str], None] | None = None,
    max_cells: int = MAX_CELLS,
    connect_timeout: float = CONNECT_TIMEOUT,
) -> SweepResult:
    """Run every cell of a sweep not already in ``out``; write the tables.

    Nothing is written before the sweep is counted (at most ``max_cells``), every cell is
    validated and the cluster answers.

    Args:
        sweep: A sweep file, a shipped study's name, or a :class:`SweepSpec`.
        out: The sweep's folder (created; reused to resume the same sweep). Default: a new
            ``runs/<sweep>-<time>``.
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        progress: Show progress on stderr.
        keep_runs: Also write each cell's run folder under ``out/runs/``.
        base_dir: Folder relative config paths are resolved against (for a SweepSpec).
        announce: Called with one-line messages and warnings (default: stderr; progress lines
            only when ``progress``).
        max_cells: Largest sweep accepted [cells].
        connect_timeout: Seconds to wait for the scheduler to answer [s].

    Raises:
        SweepError: An invalid sweep file or cell (nothing has run), a sweep larger than
            ``max_cells``, an unusable or busy folder, or a scheduler that does not answer.
    """
    require_main_guard("run_sweep()", scheduler)
    warn, say = _speakers(announce, progress)
    cells, spec, spec_text = _plan(sweep, base_dir, max_cells, warn, say)
    out = Path(out) if out is not None else None
    early = _check_out(out, spec_text, cells) if out is not None else set()
    needs_cluster = len(early) < len(cells)
    cluster = _client(workers, scheduler, connect_timeout) if needs_cluster else None
    with cluster or contextlib.nullcontext() as client:
        if out is None:
            from ..outputs import default_out_dir

            out = default_out_dir(_stem(sweep))
        with _locked(out):
            run = _Run(out, cells, workers, scheduler, client, keep_runs, tuple(spec.metrics))
            try:
                ran, skipped = run.start(spec_text, warn, say, progress)
            finally:  # the tables also on an interruption, from the cells stored so far
                rows = write_tables(out, cells, spec)
    diverged = sum(1 for r in rows if r.get("status") != "ok")
    return SweepResult(out, len(cells), ran, skipped, diverged, rows)


def _speakers(announce, progress: bool) -> tuple[Callable[[str], None], Callable[[str], None]]:
    """(warn, say): ``announce``, else stderr (``say`` only when ``progress``)."""

    def _stderr(m: str) -> None:
        print(m, file=sys.stderr, flush=True)

    return announce or _stderr, announce or (_stderr if progress else (lambda m: None))


def _plan(sweep, base_dir, max_cells: int, warn, say) -> tuple[list[Cell], SweepSpec, str]:
    """The sweep's cells (counted, then validated), its spec, and its ``sweep.yaml`` text."""
    if isinstance(sweep, SweepSpec):
        spec, folder = sweep, Path(base_dir or ".")
    else:
        spec, folder = load_sweep(sweep)
    spec, notes = deduplicate(spec)
    for note in notes:
        warn(f"sweep: warning: {note}")
    total = count_cells(spec)
    if total > max_cells:
        raise SweepTooLarge(total, max_cells, total * _first_cell_seconds(spec, folder))
    for config in unseeded(spec, folder):
        warn(
            f"sweep: warning: repeats: {spec.repeats}, but {config} has no seeded stage (no "
            "sensor, sensor fault or actuator fault with a seed): its replicas are identical"
        )
    cells = expand_cells(spec, folder, progress=_validation_progress(say), warn=warn)
    resolved = {
        "sweep": spec.model_dump(mode="json"),
        "cells": len(cells),
        "axes": ["config", *_swept_keys(spec), "repeat"],
    }
    return cells, spec, yaml.safe_dump(resolved, sort_keys=False)


def _check_out(out, spec_text: str, cells: list[Cell]) -> set[str]:
    """Check a given folder before anything starts (reads only); the cells it already holds."""
    out = Path(out)
    _check_folder(out, spec_text)
    pid = _holder(out / ".lock")
    if pid is not None:
        raise SweepBusy(str(out), pid if pid > 0 else None)
    return _finished(out / "cells", cells, lambda m: None)


@dataclass
class _Run:
    """A sweep in its locked folder."""

    out: Path
    cells: list[Cell]
    workers: int | None
    scheduler: str | None
    client: Any  # a dask.distributed.Client
    keep_runs: bool
    metrics: tuple[str, ...] = ()  # the sweep's metrics computed on request

    def start(self, spec_text: str, warn, say, progress: bool) -> tuple[int, int]:
        """Write ``sweep.yaml``, run the cells not yet stored; (ran, skipped)."""
        from ..resources import data_root

        out, cells = self.out, self.cells
        cells_dir = out / "cells"
        cells_dir.mkdir(parents=True, exist_ok=True)
        write_text_atomic(out / "sweep.yaml", spec_text)
        done = _finished(cells_dir, cells, warn)
        pending = [c for c in cells if c.key not in done]
        skipped = len(cells) - len(pending)
        if skipped:
            say(
                f"sweep: {skipped} of {len(cells)} cells already done in {out}; running {len(pending)}"
            )
        previous = read_rows(cells_dir, [c for c in cells if c.key in done])
        not_ok = sum(1 for r in previous if r.get("status") != "ok")
        bar = _Progress(len(cells), skipped, not_ok, progress)
        ran = 0
        try:
            if pending:
                ran = _run_pending(pending, cells_dir, self, bar, str(data_root()))
        finally:
            bar.close()
        return ran, skipped


def _first_cell_seconds(spec: SweepSpec, folder: Path) -> float:
    """Estimated seconds of the first base config's cell (for the size check) [s]."""
    from ..config.loading import apply_overrides, load_raw
    from ..exceptions import ImpedanceLabError
    from .spec import _config_path

    try:
        raw = apply_overrides(
            load_raw(_config_path(spec.configs[0], folder)), spec.set, cwd=folder.resolve()
        )
    except ImpedanceLabError:
        raw = {}
    return estimate_cell_seconds(raw)


def _validation_progress(say: Callable[[str], None]) -> Callable[[int, int], None]:
    """A line every 10 % while more than 1000 cells are validated."""
    state = {"next": 1, "t0": time.monotonic()}

    def report(done: int, total: int) -> None:
        if total <= 1000 or done * 10 < state["next"] * total:
            return
        rate = done / max(time.monotonic() - state["t0"], 1e-9)
        say(f"sweep: validated {done}/{total} cells ({100 * done // total} %), {rate:.0f} cells/s")
        state["next"] = 10 * done // total + 1

    return report


def _swept_keys(spec: SweepSpec) -> list[str]:
    return [*spec.grid, *spec.zip, *spec.random.keys]


def _run_pending(pending, cells_dir, run: _Run, bar, root) -> int:
    """Submit the pending cells as tasks (a task is a batch of cells, its compiled loops on
    :func:`~impedance_lab.sweep.cluster.task_threads` C++ threads); store each row as its
    task returns."""
    from dask.distributed import as_completed

    from ..interrupts import raise_pending

    client = run.client
    keep_dir = str((run.out / "runs").resolve()) if run.keep_runs else None
    extra = list(run.metrics)
    ran = 0
    n_workers = max(len(client.scheduler_info(n_workers=-1).get("workers", {})), 1)
    threads = task_threads(run.workers, run.scheduler, n_workers)
    futures = {}
    for batch in _batches(pending, (run.workers or n_workers) * threads):
        payload = [
            {"index": c.index, "key": c.key, "raw": c.raw, "name": c.config, "metrics": extra}
            for c in batch
        ]
        future = client.submit(run_cells, payload, root, keep_dir, threads, pure=False, retries=2)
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
            raise_pending()  # a Ctrl-C or SIGTERM swallowed in a clean-up callback
    finally:
        for future in futures:
            future.cancel()
    return ran

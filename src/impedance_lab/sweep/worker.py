"""A sweep's task on a worker: a batch of cells, built one by one, their compiled loops run
together on C++ threads (:func:`~impedance_lab.simulation.batch.run_experiments`)."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import time
from pathlib import Path
from typing import Any

__all__ = ["failure_reason", "run_cells"]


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


def failure_reason(exc: BaseException) -> str:
    """A cell's ``reason`` for an exception: the message of one of ours on one line; a bug's
    or a plug-in's own failure prefixed with its type."""
    from ..exceptions import ImpedanceLabError

    text = " ".join(str(exc).split())
    return text if isinstance(exc, ImpedanceLabError) else f"{type(exc).__name__}: {text}"


def run_cells(
    cells: list[dict], data_root: str, keep_dir: str | None = None, threads: int = 1
) -> list[dict]:
    """Run a batch of cells (a Dask task); every cell returns a row, never raises.

    Each cell is validated, and built as :func:`~impedance_lab.runner.run_config` builds it
    (the process's robot cache shared; a cell that differs from an earlier one of this
    worker only in its controller and impedance numbers rebuilds only those parts,
    :func:`~impedance_lab.config.groups.build_cell`), then the batch's compiled loops run together on
    ``threads`` C++ threads (:func:`~impedance_lab.simulation.batch.run_experiments`): each
    cell's metrics equal its single run's bit for bit. A cell's ``wall_s`` [s] is its build,
    its share of the batch's loop time, and its metrics.

    Args:
        cells: ``{"index", "key", "raw", "name"}`` per cell (and ``metrics``: the
            :data:`~impedance_lab.metrics.ON_REQUEST_METRICS` to add to its row).
        data_root: The driver's package-data folder (paths under it are translated).
        keep_dir: Write each cell's usual run folder under this folder.
        threads: C++ threads for the batch's compiled loops.
    """
    from ..config import build_cell, validate_config
    from ..resources import data_root as local_root
    from ..robot.cache import process_robot_cache
    from ..simulation.batch import run_experiments

    roots = (data_root, str(local_root()))
    worker = f"{socket.gethostname()}:{os.getpid()}"
    robots = process_robot_cache()  # a worker builds each robot once
    rows: list[dict[str, Any]] = []
    built: list[tuple[int, Any, Any]] = []  # (row index, config, experiment)
    seconds: list[float] = []
    for cell in cells:
        start = time.perf_counter()
        rows.append({"cell": cell["index"], "key": cell["key"]})
        try:
            raw = _translate(cell["raw"], roots)
            cfg = validate_config(raw, cell["name"])
            built.append((len(rows) - 1, cfg, build_cell(cfg, cell["name"], robots, raw)))
        except Exception as exc:  # a cell's own error: the sweep goes on
            rows[-1].update(status="error", reason=failure_reason(exc))
        seconds.append(time.perf_counter() - start)
    start = time.perf_counter()
    results = run_experiments([exp for _, _, exp in built], threads)
    share = (time.perf_counter() - start) / max(len(built), 1)
    for (i, cfg, exp), result in zip(built, results, strict=True):
        start = time.perf_counter()
        _finish(rows[i], cells[i], cfg, result, keep_dir, exp)
        seconds[i] += share + time.perf_counter() - start
    for row, wall in zip(rows, seconds, strict=True):
        row["wall_s"] = wall
        row["worker"] = worker
    return rows


def _finish(
    row: dict, cell: dict, cfg: Any, result: Any, keep_dir: str | None, exp: Any = None
) -> None:
    """A built cell's row from its result (or the exception its run raised), with the
    metrics computed on request (``cell["metrics"]``) of a run that ended ok; with
    ``keep_dir``, its run folder too (written before the row is returned)."""
    from ..config import config_to_yaml
    from ..exceptions import OutputExistsError
    from ..metrics import compute_metrics, requested_metrics
    from ..outputs import write_run

    try:
        if isinstance(result, BaseException):
            raise result
        metrics = compute_metrics(result)
        row.update(metrics.as_dict())
        if cell.get("metrics") and metrics.status == "ok":
            row.update(requested_metrics(exp, cell["metrics"]))
        if keep_dir is not None:
            dest = Path(keep_dir) / f"{cell['index']:05d}-{cell['key'][:8]}"
            for attempt in range(3):  # an earlier, interrupted run of this cell may race
                _clear_stale(dest)
                try:
                    write_run(dest, result, metrics, config_to_yaml(cfg), plot=False)
                    break
                except OutputExistsError:
                    if attempt == 2:
                        raise
    except Exception as exc:  # a bug or a plug-in's own failure: the sweep goes on
        row.update(status="error", reason=failure_reason(exc))


def _clear_stale(dest: Path) -> None:
    """Remove a run folder left without its row by an interrupted sweep (the cell runs again,
    so its folder is written again): moved aside by one rename, then deleted."""
    if not dest.exists():
        return
    aside = dest.with_name(f".{dest.name}.stale-{os.getpid()}-{time.monotonic_ns()}")
    with contextlib.suppress(FileNotFoundError):
        os.rename(dest, aside)
    shutil.rmtree(aside, ignore_errors=True)

"""One trial cell (one trial in one scenario) as a Dask task, on a worker.

A cell never raises: a run that diverges, a config its bounds make unbuildable, or a bug in a
plug-in all come back as a row with its ``status`` and ``reason``, which makes the trial
infeasible rather than crashing the study.
"""

from __future__ import annotations

import os
import socket
import time
from typing import Any

__all__ = ["run_trial_cell", "run_trial_cells"]


def _plugin_row(row: dict, exc: BaseException) -> None:
    """A cell's error row; a user plug-in's failure also as ``plugin_failure`` (the driver may
    stop the study)."""
    from ..exceptions import PluginFailure
    from ..sweep.worker import failure_reason

    row.update(status="error", reason=failure_reason(exc))
    if isinstance(exc, PluginFailure):
        row["plugin_failure"] = {
            "message": " ".join(str(exc).split()),
            "plugin": exc.plugin,
            "hook": exc.hook,
            "frames": exc.format_frames(),
        }


def run_trial_cells(
    trial: int,
    cells: list[tuple[int, dict]],
    source: str,
    data_root: str,
    threads: int = 1,
    metrics: tuple[str, ...] = (),
) -> list[dict[str, Any]]:
    """Validate (cached), build (cached robots; a cell that differs from an earlier one of
    this worker only in its controller and impedance numbers rebuilds only those parts,
    :func:`~impedance_lab.config.groups.build_cell`) and run a trial's cells as one batch: their
    compiled loops together on ``threads`` C++ threads
    (:func:`~impedance_lab.simulation.batch.run_experiments`), each row equal to
    :func:`run_trial_cell`'s bit for bit (but the wall times).

    Args:
        trial: Optuna's trial number.
        cells: (scenario index, raw config mapping) per cell.
        source: The base config's path (for messages and relative paths).
        data_root: The driver's package-data folder (paths under it are translated).
        threads: C++ threads for the compiled loops.
        metrics: The metrics computed on request to add to each row of a run that ended ok
            (:data:`~impedance_lab.metrics.ON_REQUEST_METRICS`).

    Returns:
        One row per cell, in order, as :func:`run_trial_cell`'s; ``wall_s`` [s] is the cell's
        build, its share of the batch's loop time, and its metrics.
    """
    from ..config import build_cell
    from ..resources import data_root as local_root
    from ..simulation.batch import run_experiments
    from ..sweep.engine import _translate
    from .cache import cached_config, worker_robot_cache

    worker = f"{socket.gethostname()}:{os.getpid()}"
    rows: list[dict[str, Any]] = []
    built: list[tuple[int, Any]] = []
    seconds: list[float] = []
    for scenario, raw in cells:
        start = time.perf_counter()
        rows.append({"trial": trial, "scenario": scenario})
        try:
            local = _translate(raw, (data_root, str(local_root())))
            cfg = cached_config(local, source)
            exp = build_cell(cfg, source, worker_robot_cache(), local)
            built.append((len(rows) - 1, exp))
        except Exception as exc:  # the cell's own failure: the trial is infeasible
            _plugin_row(rows[-1], exc)
        seconds.append(time.perf_counter() - start)
    start = time.perf_counter()
    results = run_experiments([exp for _, exp in built], threads)
    share = (time.perf_counter() - start) / max(len(built), 1)
    for (i, exp), result in zip(built, results, strict=True):
        start = time.perf_counter()
        _finish(rows[i], exp, result, metrics)
        seconds[i] += share + time.perf_counter() - start
    for row, wall in zip(rows, seconds, strict=True):
        row["wall_s"] = wall
        row["worker"] = worker
    return rows


def _finish(row: dict, exp: Any, result: Any, metrics: tuple[str, ...]) -> None:
    """A built cell's row from its result (or the exception its run raised), with the
    metrics computed on request of a run that ended ok."""
    from ..metrics import compute_metrics, requested_metrics

    try:
        if isinstance(result, BaseException):
            raise result
        row.update(compute_metrics(result).as_dict())
        if metrics and row.get("status") == "ok":
            row.update(requested_metrics(exp, metrics))
    except Exception as exc:
        _plugin_row(row, exc)


def run_trial_cell(
    trial: int, scenario: int, raw: dict, source: str, data_root: str
) -> dict[str, Any]:
    """Validate (cached), build (cached robots) and run one trial cell; its metrics as a row.

    Args:
        trial: Optuna's trial number.
        scenario: The scenario's index.
        raw: The cell's raw config mapping.
        source: The base config's path (for messages and relative paths).
        data_root: The driver's package-data folder (paths under it are translated).

    Returns:
        ``trial``, ``scenario``, every metric of :class:`~impedance_lab.metrics.Metrics`,
        ``wall_s`` (the cell's wall time [s]) and ``worker`` (host:pid); a cell whose user
        plug-in failed also has ``plugin_failure`` (its message, plug-in, hook and the
        user's own traceback frames as text).
    """
    return run_trial_cells(trial, [(scenario, raw)], source, data_root)[0]

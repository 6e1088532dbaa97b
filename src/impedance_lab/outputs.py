"""Writing runs to disk: atomically, and never over an earlier run.

A run folder is written into a hidden staging folder beside its destination and renamed into
place at the end, so a folder either holds a complete run or does not exist. A destination
that already holds files is refused (:class:`~impedance_lab.exceptions.OutputExistsError`).
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .exceptions import OutputError, OutputExistsError
from .metrics import Metrics
from .simulation.result import Result

__all__ = ["default_out_dir", "staged_dir", "write_json", "write_run", "write_text_atomic"]


def default_out_dir(name: str, root: str | Path = "runs") -> Path:
    """``runs/<name>-<YYYYmmdd-HHMMSS>`` (with a numeric suffix if that exists already)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = Path(root) / f"{name}-{stamp}"
    path, i = base, 2
    while path.exists():
        path = base.with_name(f"{base.name}-{i}")
        i += 1
    return path


def _check_free(path: Path) -> None:
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        raise OutputExistsError(str(path))


@contextmanager
def staged_dir(path: str | Path) -> Iterator[Path]:
    """Yield a staging folder; on success it becomes ``path`` by one rename, else it is removed.

    Raises:
        OutputExistsError: ``path`` exists and is not an empty folder.
    """
    path = Path(path)
    _check_free(path)
    staging = path.parent / f".{path.name}.partial-{os.getpid()}"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if staging.exists():
            shutil.rmtree(staging)
        staging.mkdir()
    except OSError as exc:
        raise OutputError(str(path), exc.strerror or str(exc)) from None
    try:
        yield staging
        _check_free(path)  # nobody took it meanwhile
        if path.exists():
            path.rmdir()
        os.rename(staging, path)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_json(path: str | Path, data) -> None:
    """Atomic JSON dump (NaN written as null)."""

    def clean(v):
        if isinstance(v, float) and not np.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [clean(x) for x in v]
        return v

    write_text_atomic(path, json.dumps(clean(data), indent=2) + "\n")


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Columns of equal length as CSV with a header row."""
    names = list(columns)
    data = (
        np.column_stack([np.asarray(columns[n], float) for n in names])
        if names
        else np.empty((0, 0))
    )
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in data:
            writer.writerow([f"{v:.10g}" for v in row])


def write_run(
    out_dir: str | Path,
    result: Result,
    metrics: Metrics,
    config_yaml: str,
    plot: bool = True,
) -> Path:
    """Write a run folder: config.yaml, trajectory.csv, metrics.json and plot.png.

    Returns:
        The folder written.
    """
    out_dir = Path(out_dir)
    with staged_dir(out_dir) as stage:
        (stage / "config.yaml").write_text(config_yaml)
        write_csv(stage / "trajectory.csv", result.columns())
        data = metrics.as_dict()
        data["name"] = result.meta.get("name", "")
        data["task_axes"] = list(result.task_axes)
        write_json(stage / "metrics.json", data)
        if plot and result.steps > 1:
            from .plotting import plot_run

            plot_run(result, stage / "plot.png")
    return out_dir

"""Writing runs to disk: atomically, and never over an earlier run.

A run folder is written into a hidden staging folder beside its destination and renamed into
place at the end, so a folder either holds a complete run or does not exist. A destination
that already holds files is refused (:class:`~impedance_lab.exceptions.OutputExistsError`).
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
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

__all__ = [
    "default_out_dir",
    "override_suffix",
    "staged_dir",
    "write_bytes_atomic",
    "write_json",
    "write_run",
    "write_text_atomic",
]


def override_suffix(overrides: list[str] | None) -> str:
    """A short, stable tag of a list of ``--set`` overrides: ``set-1a2b3c`` ("" for none)."""
    if not overrides:
        return ""
    digest = hashlib.sha1("\n".join(overrides).encode("utf-8", "surrogateescape")).hexdigest()
    return f"set-{digest[:6]}"


def default_out_dir(name: str, root: str | Path = "runs", suffix: str = "") -> Path:
    """A new, reserved folder ``runs/<name>[-<suffix>]-<YYYYmmdd-HHMMSS>[-k]``.

    The folder is created empty here (``mkdir`` fails if another process took the name
    first, and then the next ``-k`` is tried), so two runs started in the same second never
    collide; :func:`staged_dir` then renames the finished run onto it.
    """
    stamp = time.strftime("%Y%m%d-%H%M%S")
    stem = f"{name}-{suffix}-{stamp}" if suffix else f"{name}-{stamp}"
    root = Path(root)
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(str(root), exc.strerror or str(exc)) from None
    for i in range(1, 10_000):
        path = root / (stem if i == 1 else f"{stem}-{i}")
        try:
            path.mkdir()
        except FileExistsError:
            continue
        except OSError as exc:
            raise OutputError(str(path), exc.strerror or str(exc)) from None
        return path
    raise OutputError(str(root / stem), "no free name")  # pragma: no cover


def _check_free(path: Path) -> None:
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        raise OutputExistsError(str(path))


@contextmanager
def staged_dir(path: str | Path) -> Iterator[Path]:
    """Yield a staging folder; on success it becomes ``path`` by one rename, else it is removed.

    ``path`` may be an empty folder (e.g. reserved by :func:`default_out_dir`): the rename
    replaces it atomically. On failure or interruption (Ctrl-C, SIGTERM) the staging folder is
    removed, and so is ``path`` if this call created it or it was an empty reservation.

    Raises:
        OutputExistsError: ``path`` exists and is not an empty folder.
    """
    path = Path(path)
    _check_free(path)
    reserved = path.is_dir()
    staging = path.parent / f".{path.name}.partial-{os.getpid()}"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if staging.exists():
            shutil.rmtree(staging)
        staging.mkdir()
    except OSError as exc:
        raise OutputError(str(path), exc.strerror or str(exc)) from None
    done = False
    try:
        yield staging
        try:
            os.rename(staging, path)  # replaces an empty folder; fails on a non-empty one
        except OSError:
            raise OutputExistsError(str(path)) from None
        done = True
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
        if not done and reserved and path.is_dir() and not any(path.iterdir()):
            with contextlib.suppress(OSError):
                path.rmdir()


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_bytes_atomic(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_bytes(data)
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
    provenance: dict | None = None,
) -> Path:
    """Write a run folder: config.yaml, trajectory.csv, metrics.json and (unless ``plot`` is
    False) plot.png.

    Args:
        provenance: ``source`` (the config file) and ``overrides`` (the ``--set`` items): put
            in metrics.json and, as comments, at the top of config.yaml.

    Returns:
        The folder written.
    """
    out_dir = Path(out_dir)
    provenance = provenance or {}
    header = ""
    if provenance:

        def one_line(text: object) -> str:
            return str(text).replace("\r", "\\r").replace("\n", "\\n")

        header = f"# resolved from {one_line(provenance.get('source', '?'))}\n"
        for item in provenance.get("overrides") or []:
            header += f"# --set {one_line(item)}\n"
    with staged_dir(out_dir) as stage:
        (stage / "config.yaml").write_text(header + config_yaml, encoding="utf-8")
        write_csv(stage / "trajectory.csv", result.columns())
        data = metrics.as_dict()
        data["name"] = result.meta.get("name", "")
        data["task_axes"] = list(result.task_axes)
        data["faults"] = list(result.meta.get("faults", []))
        if result.meta.get("disturbances"):
            data["disturbances"] = list(result.meta["disturbances"])
        if result.meta.get("controller_info"):
            data["controller_info"] = result.meta["controller_info"]
        if "joint_friction" in result.meta:
            data["joint_friction"] = result.meta["joint_friction"]
        data["engine"] = result.meta.get("engine", "python")
        if "plant" in result.meta:  # MuJoCo's plant: its version, contact and meshes
            data["plant"] = result.meta["plant"]
        data.update(provenance)
        write_json(stage / "metrics.json", data)
        if plot and result.steps > 1:
            from .plotting import plot_run

            plot_run(result, stage / "plot.png")
    return out_dir

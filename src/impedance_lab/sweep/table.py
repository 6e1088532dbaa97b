"""A sweep's results table: one row per finished cell, as Parquet (pyarrow) and CSV.

Columns: ``config``, each swept key verbatim (``simulation.dt``), ``repeat``, ``status``,
``reason``, ``t_end``, every metric of ``metrics.json``, ``wall_s`` (the cell's wall time [s]),
``worker`` (host:pid), then ``cell`` (index) and ``key`` (hash of the resolved config).
Swept values that are not scalars (vectors) are stored as JSON text.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Any

from ..metrics import DEFLECTION_METRICS, ON_REQUEST_METRICS, metric_names
from ..outputs import write_text_atomic

__all__ = ["COLUMNS_AFTER_KEYS", "read_rows", "read_stored", "write_tables"]

_METRICS = [name for name in metric_names() if name not in ("status", "reason", "t_end")]
#: Columns after ``config`` and the swept keys, in order.
COLUMNS_AFTER_KEYS = [
    "repeat",
    "status",
    "reason",
    "t_end",
    *_METRICS,
    *(column for columns in ON_REQUEST_METRICS.values() for column in columns),
    "wall_s",
    "worker",
    "cell",
    "key",
]


def _scalar(value: Any) -> Any:
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return json.dumps(value)


def read_stored(path: Path) -> tuple[dict | None, str]:
    """One cell's stored row, or None and what is wrong with its file ("" when whole)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None, "missing"
    except (OSError, UnicodeDecodeError) as exc:
        return None, f"unreadable: {type(exc).__name__}"
    if not text.strip():
        return None, "empty"
    try:
        stored = json.loads(text)
    except ValueError as exc:
        return None, f"not JSON: {exc}"
    if not isinstance(stored, dict):
        return None, f"not a mapping but a {type(stored).__name__}"
    if stored.get("key") != path.stem or not isinstance(stored.get("status"), str):
        return None, "not this cell's row (no matching key and status)"
    return stored, ""


def read_rows(cells_dir: Path, cells: list) -> list[dict]:
    """The stored rows of ``cells`` (those finished whole), in cell order, with the cell's
    columns; a damaged row file is skipped (its cell is not done)."""
    rows = []
    for cell in cells:
        path = cells_dir / f"{cell.key}.json"
        stored, _ = read_stored(path)
        if stored is None:
            continue
        row = {"config": cell.config, **{k: _scalar(v) for k, v in cell.values.items()}}
        row["repeat"] = cell.repeat
        for name in COLUMNS_AFTER_KEYS:
            if name not in row:
                row[name] = stored.get(name)
        row["cell"], row["key"] = cell.index, cell.key
        rows.append(row)
    return rows


def _uniform(rows: list[dict], column: str) -> None:
    """A column mixing numbers and text becomes text (Parquet needs one type)."""
    kinds = {type(r[column]) for r in rows if r.get(column) is not None}
    if str in kinds and len(kinds) > 1:
        for r in rows:
            if r.get(column) is not None:
                r[column] = str(r[column])
    elif kinds == {int, float}:
        for r in rows:
            if r.get(column) is not None:
                r[column] = float(r[column])


def write_tables(out: Path, cells: list, spec) -> list[dict]:
    """Write ``results.parquet`` and ``results.csv`` (atomically) from the finished cells."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = read_rows(out / "cells", cells)
    keys = [*spec.grid, *spec.zip, *spec.random.keys]
    columns = ["config", *keys, *COLUMNS_AFTER_KEYS]
    # A deflection column of a task axis no cell has (rx on a planar arm) is left out, and
    # so is a metric computed on request the sweep did not ask for.
    asked = {c for name in getattr(spec, "metrics", ()) for c in ON_REQUEST_METRICS[name]}
    on_request = {c for columns in ON_REQUEST_METRICS.values() for c in columns} - asked
    columns = [
        c
        for c in columns
        if c not in on_request
        and (c not in DEFLECTION_METRICS or any(r.get(c) is not None for r in rows))
    ]
    rows = [{c: r.get(c) for c in columns} for r in rows]
    for c in columns:
        _uniform(rows, c)
    table = pa.Table.from_pylist(rows, schema=None) if rows else pa.table({c: [] for c in columns})
    tmp = out / f".results.parquet.tmp-{os.getpid()}"
    pq.write_table(table, tmp)
    os.replace(tmp, out / "results.parquet")
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(columns)
    for r in rows:
        writer.writerow(
            [
                "" if r[c] is None else (repr(r[c]) if isinstance(r[c], float) else r[c])
                for c in columns
            ]
        )
    write_text_atomic(out / "results.csv", buffer.getvalue())
    return rows

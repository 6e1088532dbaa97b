"""A tune's trials table, rebuilt from its database: ``trials.parquet`` and ``trials.csv``.

One row per finished trial × scenario, in trial then scenario order. Columns: ``trial``
(Optuna's number), ``scenario`` (its index), ``value`` (the trial's objective, empty where
infeasible; ``value_1`` too for a Pareto study), each parameter under its Optuna name (the
dotted key, ``key[i]`` per axis; with a ``search`` block, each one's range as ``<param>.low`` and
``<param>.high``: widened ranges are seen per trial), then ``status`` and ``reason`` (the scenario's own, else the
trial's infeasibility), every metric of ``metrics.json``, ``wall_s`` and ``worker``. Trials an
interruption cut short are not rows (they never finished).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

from ..metrics import ON_REQUEST_METRICS, metric_names
from ..outputs import write_bytes_atomic, write_text_atomic
from .setup import TuneSetup

__all__ = ["trial_rows", "write_tables"]

_METRICS = [name for name in metric_names() if name not in ("status", "reason")]


def _columns(setup: TuneSetup) -> list[str]:
    n_obj = len(setup.spec.objectives())
    values = ["value"] + [f"value_{i}" for i in range(1, n_obj)]
    return [
        "trial",
        "scenario",
        *values,
        *(d.name for d in setup.dimensions),
        *_range_columns(setup),
        "status",
        "reason",
        *_METRICS,
        *(c for name in setup.requested_metrics for c in ON_REQUEST_METRICS[name]),
        "wall_s",
        "worker",
    ]


def _range_columns(setup: TuneSetup) -> list[str]:
    """With a ``search`` block: each parameter's range the trial was drawn from."""
    if setup.spec.search is None:
        return []
    return [f"{d.name}.{b}" for d in setup.dimensions for b in ("low", "high")]


def trial_rows(study, setup: TuneSetup) -> list[dict[str, Any]]:
    """Every finished trial's scenario rows as table rows (column order of the table)."""
    from optuna.trial import TrialState

    columns = _columns(setup)
    n_obj = len(setup.spec.objectives())
    out = []
    for t in sorted(study.get_trials(deepcopy=False), key=lambda t: t.number):
        if t.state != TrialState.COMPLETE:
            continue  # cut short by an interruption: never finished
        feasible = "reason" not in t.user_attrs
        for row in t.user_attrs.get("rows", []):
            r: dict[str, Any] = {c: None for c in columns}
            r.update({k: v for k, v in row.items() if k in r})
            r["trial"], r["scenario"] = t.number, row["scenario"]
            for i in range(n_obj):
                r["value" if i == 0 else f"value_{i}"] = t.values[i] if feasible else None
            r.update({d.name: t.params.get(d.name) for d in setup.dimensions})
            for c in _range_columns(setup):
                name, b = c.rsplit(".", 1)
                dist = t.distributions.get(name)
                r[c] = float(getattr(dist, b)) if dist is not None else None
            if not feasible and row.get("status") == "ok":
                r["reason"] = t.user_attrs["reason"]
            r["reason"] = r["reason"] or ""
            out.append(r)
    return out


def _arrow_type(values: list):
    import pyarrow as pa

    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.bool_()
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.int64()
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.float64()
    return pa.string()


def write_tables(out: Path, study, setup: TuneSetup) -> list[Path]:
    """Write ``trials.parquet`` and ``trials.csv`` (atomically); returns their paths."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = trial_rows(study, setup)
    columns = _columns(setup)
    arrays = {}
    for c in columns:
        values = [r[c] for r in rows]
        kind = _arrow_type(values)
        if kind == pa.string():
            values = [None if v is None else str(v) for v in values]
        arrays[c] = pa.array(values, type=kind)
    buffer = io.BytesIO()
    pq.write_table(pa.table(arrays), buffer)
    write_bytes_atomic(out / "trials.parquet", buffer.getvalue())
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(columns)
    for r in rows:
        writer.writerow(["" if _blank(r[c]) else r[c] for c in columns])
    write_text_atomic(out / "trials.csv", text.getvalue())
    return [out / "trials.parquet", out / "trials.csv"]


def _blank(v: Any) -> bool:
    return v is None

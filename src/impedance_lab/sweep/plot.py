"""Plots of a sweep's results table: a heatmap over two keys, or lines over one key.

Cells that did not finish ``ok`` are drawn as a black × (never left blank); an axis whose
values are all positive and span more than a decade is logarithmic, and so is the colour
scale of a metric that does.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .spec import SweepError

__all__ = ["plot_sweep"]


def _load(out: Path) -> list[dict]:
    import pyarrow.parquet as pq

    path = out / "results.parquet"
    if not path.is_file():
        raise SweepError(f"{out} has no results.parquet (run 'impedance-lab sweep' into it first)")
    try:
        return pq.read_table(path).to_pylist()
    except Exception as exc:
        raise SweepError(f"{path} cannot be read: {exc}") from None


def _spans_decades(values: list[float]) -> bool:
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    return bool(v) and min(v) > 0 and max(v) / min(v) > 10


def _ordered(values: list[Any]) -> list[Any]:
    unique = list(dict.fromkeys(values))
    try:
        return sorted(unique)
    except TypeError:
        return unique


def _free_name(path: Path) -> Path:
    candidate, i = path, 2
    while candidate.exists():
        candidate = path.with_name(f"{path.stem}-{i}{path.suffix}")
        i += 1
    return candidate


def plot_sweep(
    out: str | Path,
    x: str,
    y: str | None = None,
    metric: str = "sse_force",
    by: str | None = None,
    where: list[str] | None = None,
) -> Path:
    """Draw ``metric`` over ``x`` (lines, one per value of ``by``) or over ``x`` and ``y``
    (a heatmap, one panel per value of ``by``); write a PNG in the sweep folder.

    Repeats of a cell are averaged (ok cells only); a point is marked diverged when every
    repeat there failed. ``where`` keeps only rows whose column equals a value
    (``["description=paper"]``, compared as text).

    Returns:
        The PNG written (a new name; an earlier plot is never overwritten).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from ..outputs import write_bytes_atomic

    out = Path(out)
    rows = _load(out)
    if not rows:
        raise SweepError(f"{out}: the results table is empty")
    columns = list(rows[0])
    for item in where or []:
        key, sep, value = item.partition("=")
        if not sep or key not in columns:
            raise SweepError(f"--where {item!r}: expected COLUMN=VALUE with a column of {out}")
        rows = [r for r in rows if str(r[key]) == value]
        if not rows:
            raise SweepError(f"--where {item!r} leaves no rows")
    for name_, what in ((x, "--x"), (y, "--y"), (by, "--by"), (metric, "--metric")):
        if name_ is not None and name_ not in columns:
            raise SweepError(f"{what} {name_!r} is not a column; columns: {', '.join(columns)}")
    groups = _ordered([r[by] for r in rows]) if by else [None]
    xs = _ordered([r[x] for r in rows])
    ys = _ordered([r[y] for r in rows]) if y else [None]

    def cell_value(g, xv, yv) -> tuple[float, bool]:
        here = [
            r
            for r in rows
            if r[x] == xv and (y is None or r[y] == yv) and (by is None or r[by] == g)
        ]
        ok = [r[metric] for r in here if r["status"] == "ok" and r[metric] is not None]
        return (float(np.mean(ok)) if ok else math.nan), bool(here) and not ok

    fig, axes = plt.subplots(
        1,
        len(groups) if y else 1,
        figsize=(5.2 * (len(groups) if y else 1) + 1, 4.2),
        squeeze=False,
    )
    values = [r[metric] for r in rows if r["status"] == "ok" and r[metric] is not None]
    log_metric = _spans_decades(values)
    if y is None:
        ax = axes[0][0]
        for g in groups:
            pts = [(xv, *cell_value(g, xv, None)) for xv in xs]
            label = f"{by} = {g}" if by else metric
            line = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)[0]
            failed = [p[0] for p in pts if p[2]]
            if failed:
                finite = [v for v in values if math.isfinite(v)] or [1.0]
                ax.plot(
                    failed, [max(finite)] * len(failed), "x", color=line.get_color(), ms=10, mew=2
                )
        ax.plot([], [], "kx", ms=10, mew=2, label="diverged / error")
        ax.set_xlabel(x)
        ax.set_ylabel(metric)
        if _spans_decades(xs):
            ax.set_xscale("log")
        if log_metric:
            ax.set_yscale("log")
        ax.legend(fontsize=7, bbox_to_anchor=(1.02, 1.0), loc="upper left")
        ax.grid(True, alpha=0.3)
    else:
        norm = LogNorm(min(values), max(values)) if log_metric and values else None
        for ax, g in zip(axes[0], groups, strict=True):
            heat = np.full((len(ys), len(xs)), np.nan)
            bad = np.zeros(heat.shape, dtype=bool)
            for i, yv in enumerate(ys):
                for j, xv in enumerate(xs):
                    heat[i, j], bad[i, j] = cell_value(g, xv, yv)
            image = ax.imshow(heat, origin="lower", aspect="auto", norm=norm, cmap="viridis")
            for i, j in zip(*np.nonzero(bad), strict=True):
                ax.plot(j, i, "x", color="red", ms=12, mew=2.5)
            ax.set_xticks(
                range(len(xs)),
                [f"{v:g}" if isinstance(v, float) else str(v) for v in xs],
                rotation=45,
                fontsize=7,
            )
            ax.set_yticks(
                range(len(ys)),
                [f"{v:g}" if isinstance(v, float) else str(v) for v in ys],
                fontsize=7,
            )
            ax.set_xlabel(x)
            ax.set_ylabel(y)
            ax.set_title(f"{by} = {g}" if by else metric, fontsize=9)
            fig.colorbar(image, ax=ax, label=metric)
        fig.suptitle(f"{metric} (red ×: diverged or error)", fontsize=10)
    fig.tight_layout()
    name = f"sweep-{metric}-{x}" + (f"-{y}" if y else "") + (f"-by-{by}" if by else "")
    name += "".join(f"-{w}" for w in where or []) + ".png"
    path = _free_name(out / name.replace("/", "_"))
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())
    return path

"""Plots of a sweep's results table: a heatmap over two keys, or lines over one key.

Nothing is combined silently: when cells differ in a swept key that is not plotted (nor
pinned by ``--where``), the plot is refused unless ``agg`` (mean, max or min) is chosen, and
the title then says over what. Repeats of a cell are averaged (said in the title). Every cell
that did not finish ``ok`` is drawn as a ×, even where other cells at that point did; a
heatmap of at most 100 cells writes each value in its cell. Axis labels carry the key's unit.
An axis whose values are all positive and span more than a decade is logarithmic, and so is
the colour scale of a metric that does.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import SweepError
from .columns import (
    _AGG,
    _label,
    _load,
    _matches,
    _number,
    _ordered,
    _short_list,
    _spans_decades,
    _swept,
    json_key,
    unit_of,
)

__all__ = ["json_key", "plot_sweep", "sweep_figure", "unit_of"]


def _free_name(path: Path) -> Path:
    candidate, i = path, 2
    while candidate.exists():
        candidate = path.with_name(f"{path.stem}-{i}{path.suffix}")
        i += 1
    return candidate


def sweep_figure(
    out: str | Path,
    x: str,
    y: str | None = None,
    metric: str = "sse_force",
    by: str | None = None,
    where: list[str] | None = None,
    agg: str | None = None,
) -> tuple[Any, str]:
    """The figure :func:`plot_sweep` saves, and the file name it saves it under (same
    arguments, same errors)."""
    from matplotlib.figure import Figure

    out = Path(out)
    rows = _load(out)
    if not rows:
        raise SweepError(f"{out}: the results table is empty")
    columns = list(rows[0])
    _check_columns(rows, columns, x, y, by, metric, agg)
    rows = _kept(rows, columns, where, out)
    over = [
        k
        for k in _swept(columns)
        if k not in {x, y, by} and len({json_key(r[k]) for r in rows}) > 1
    ]
    if over and agg is None:
        counts = ", ".join(f"{k} ({len({json_key(r[k]) for r in rows})} values)" for k in over)
        raise SweepError(
            f"the plot would combine cells over {counts}: pin each with --where KEY=VALUE, "
            "or combine them with --agg mean|max|min"
        )
    cells = _Cells(rows, x, y, by, metric, over, _AGG[agg or "mean"])
    repeats = len({r.get("repeat") for r in rows})
    notes = []
    if over:
        notes.append(f"{agg} over {', '.join(over)}")
    if repeats > 1:
        notes.append(f"mean of {repeats} repeats" if not over else f"{repeats} repeats")
    note = f" ({'; '.join(notes)})" if notes else ""
    groups = _ordered([r[by] for r in rows]) if by else [None]
    xs = _ordered([r[x] for r in rows])
    ys = _ordered([r[y] for r in rows]) if y else [None]
    panels = len(groups) if y else 1
    # A heatmap's panel widens with its columns (about 0.55 in per printed value), so the
    # values never overlap; lines keep 5.2 in.
    panel_width = max(5.2, 0.58 * len(xs) + 1.6) if y else 5.2
    fig = Figure(
        figsize=(panel_width * panels + 1, 4.2 if y is None else max(4.2, 0.4 * len(ys) + 2.2))
    )
    axes = fig.subplots(1, panels, squeeze=False)
    if y is None:
        _draw_lines(axes[0][0], cells, groups, xs, note)
    else:
        _draw_heatmaps(fig, axes[0], cells, groups, xs, ys)
        fig.suptitle(f"{metric}{note} (red ×: diverged or error)", fontsize=10)
    fig.tight_layout()
    name = f"sweep-{metric}-{x}" + (f"-{y}" if y else "") + (f"-by-{by}" if by else "")
    name += "".join(f"-{w}" for w in where or []) + (f"-{agg}" if over else "") + ".png"
    return fig, name.replace("/", "_")


def _check_columns(rows, columns, x, y, by, metric, agg) -> None:
    """The plotted columns exist, differ, hold one number or name per cell; the metric is
    numeric and ``agg`` known. Raises :class:`SweepError` naming the option."""
    for name_, what in ((x, "--x"), (y, "--y"), (by, "--by"), (metric, "--metric")):
        if name_ is not None and name_ not in columns:
            raise SweepError(f"{what} {name_!r} is not a column; columns: {', '.join(columns)}")
    named = [(n, w) for n, w in ((x, "--x"), (y, "--y"), (by, "--by")) if n is not None]
    for i, (n, w) in enumerate(named):
        for n2, w2 in named[:i]:
            if n == n2:
                raise SweepError(f"{w2} and {w} are both {n!r}: choose two different columns")
    for name_, what in ((x, "--x"), (y, "--y"), (by, "--by")):
        listed = next((r[name_] for r in rows if isinstance(r.get(name_), (list, tuple))), None)
        if name_ is not None and listed is not None:
            raise SweepError(
                f"{what} {name_!r} holds lists (e.g. {_short_list(listed)}): an axis or a line "
                "needs one number or name per cell; pin it with --where "
                f"{name_}=[...], or combine over it with --agg mean|max|min"
            )
    if agg is not None and agg not in _AGG:
        raise SweepError(f"--agg {agg!r}: choose one of {', '.join(_AGG)}")
    numeric = [
        c
        for c in columns
        if any(_number(r[c]) is not None for r in rows)
        and not any(isinstance(r[c], str) for r in rows)
    ]
    if metric not in numeric:
        raise SweepError(
            f"--metric {metric!r} is not a numeric column; numeric columns: "
            + ", ".join(c for c in numeric if c not in _swept(columns) and c != "cell")
        )


def _kept(rows: list[dict], columns: list[str], where: list[str] | None, out: Path) -> list[dict]:
    """The rows that every ``--where COLUMN=VALUE`` keeps (none left: :class:`SweepError`)."""
    for item in where or []:
        key, sep, value = item.partition("=")
        if not sep or key not in columns:
            raise SweepError(f"--where {item!r}: expected COLUMN=VALUE with a column of {out}")
        rows = [r for r in rows if _matches(r[key], value)]
        if not rows:
            raise SweepError(f"--where {item!r} leaves no rows")
    return rows


class _Cells:
    """The table's rows seen as points (group, x, y) of one metric."""

    def __init__(self, rows, x, y, by, metric, over, combine) -> None:
        self.rows, self.x, self.y, self.by, self.metric = rows, x, y, by, metric
        self.over, self.combine = over, combine
        #: The metric of every ok cell (the colour and axis range).
        self.values = [
            float(r[metric]) for r in rows if r["status"] == "ok" and _number(r[metric]) is not None
        ]

    def value(self, g, xv, yv) -> tuple[float, int]:
        """The combined metric of the ok cells at a point, and how many cells there failed."""
        x, y, by, metric, over = self.x, self.y, self.by, self.metric, self.over
        here = [
            r
            for r in self.rows
            if r[x] == xv and (y is None or r[y] == yv) and (by is None or r[by] == g)
        ]
        ok = [r for r in here if r["status"] == "ok" and _number(r[metric]) is not None]
        failed = len(here) - len([r for r in here if r["status"] == "ok"])
        if not ok:
            return math.nan, failed
        if over:  # repeats first averaged per combination, then combined over the keys
            per: dict[str, list[float]] = {}
            for r in ok:
                per.setdefault(json_key([r[k] for k in over]), []).append(float(r[metric]))
            return float(self.combine([float(np.mean(v)) for v in per.values()])), failed
        return float(np.mean([float(r[metric]) for r in ok])), failed


def _draw_lines(ax, cells: _Cells, groups: list, xs: list, note: str) -> None:
    """The metric over x, one line per group; a failed cell is a × at the top of the range."""
    by, metric, values = cells.by, cells.metric, cells.values
    for g in groups:
        pts = [(xv, *cells.value(g, xv, None)) for xv in xs]
        label = f"{by} = {g}" if by else metric
        line = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)[0]
        finite = [v for v in values if math.isfinite(v)] or [1.0]
        for xv, _, failed in pts:
            if not failed:
                continue
            ax.plot([xv], [max(finite)], "x", color=line.get_color(), ms=10, mew=2)
            if failed > 1:
                ax.annotate(
                    f"{failed}×", (xv, max(finite)), textcoords="offset points",
                    xytext=(6, 4), fontsize=7, color=line.get_color(),
                )  # fmt: skip
    ax.plot([], [], "kx", ms=10, mew=2, label="diverged / error (n× = n cells)")
    ax.set_xlabel(_label(cells.x))
    ax.set_ylabel(_label(metric))
    ax.set_title(f"{metric}{note}", fontsize=9)
    if _spans_decades(xs):
        ax.set_xscale("log")
    if _spans_decades(values):
        ax.set_yscale("log")
    ax.legend(fontsize=7, bbox_to_anchor=(1.02, 1.0), loc="upper left")
    ax.grid(True, alpha=0.3)


def _draw_heatmaps(fig, axes, cells: _Cells, groups: list, xs: list, ys: list) -> None:
    """The metric over (x, y), one heatmap panel per group, log-coloured when it spans decades."""
    from matplotlib.colors import LogNorm

    values = cells.values
    norm = LogNorm(min(values), max(values)) if _spans_decades(values) and values else None
    for ax, g in zip(axes, groups, strict=True):
        heat = np.full((len(ys), len(xs)), np.nan)
        bad = np.zeros(heat.shape, dtype=int)
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                heat[i, j], bad[i, j] = cells.value(g, xv, yv)
        image = ax.imshow(heat, origin="lower", aspect="auto", norm=norm, cmap="viridis")
        _mark_cells(ax, heat, bad)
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
        ax.set_xlabel(_label(cells.x))
        ax.set_ylabel(_label(cells.y))
        ax.set_title(f"{cells.by} = {g}" if cells.by else cells.metric, fontsize=9)
        fig.colorbar(image, ax=ax, label=_label(cells.metric))


def _mark_cells(ax, heat: np.ndarray, bad: np.ndarray) -> None:
    """A red × (n× for n cells) on each failed cell, and the value printed on each finite one
    when the map has at most 100 cells."""
    for i, j in zip(*np.nonzero(bad), strict=True):
        ax.plot(j, i, "x", color="red", ms=12, mew=2.5)
        if bad[i, j] > 1:
            ax.annotate(
                f"{bad[i, j]}×",
                (j, i),
                xytext=(6, 6),
                textcoords="offset points",
                fontsize=6,
                color="red",
            )
    if heat.size <= 100:
        for i, j in zip(*np.nonzero(np.isfinite(heat)), strict=True):
            ax.text(
                j,
                i - 0.28 if bad[i, j] else i,
                f"{heat[i, j]:.3g}",
                ha="center",
                va="center",
                fontsize=6,
                color="white",
                bbox={"facecolor": "black", "alpha": 0.35, "pad": 0.5, "lw": 0},
            )


def plot_sweep(
    out: str | Path,
    x: str,
    y: str | None = None,
    metric: str = "sse_force",
    by: str | None = None,
    where: list[str] | None = None,
    agg: str | None = None,
) -> Path:
    """Draw ``metric`` over ``x`` (lines, one per value of ``by``) or over ``x`` and ``y``
    (a heatmap, one panel per value of ``by``); write a PNG in the sweep folder.

    Repeats of a cell are averaged (ok cells only). Cells differing in a swept key that is
    neither plotted nor pinned by ``where`` are combined only with ``agg`` (``mean``, ``max``
    or ``min``, said in the title); every cell that did not finish ok is drawn as a ×.
    ``where`` keeps only rows whose column equals a value (``["simulation.dt=0.001"]``;
    numbers compare as numbers).

    Raises:
        SweepError: A column that is not in the table, ``x`` equal to ``y``, a text column as
            the metric, or cells that would be combined without ``agg``.

    Returns:
        The PNG written (a new name; an earlier plot is never overwritten).
    """
    import io

    from ..outputs import write_bytes_atomic

    fig, name = sweep_figure(out, x, y, metric, by, where, agg)
    path = _free_name(Path(out) / name)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=130)
    write_bytes_atomic(path, buffer.getvalue())
    return path

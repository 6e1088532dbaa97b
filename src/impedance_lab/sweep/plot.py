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
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import SweepError

__all__ = ["plot_sweep", "sweep_figure"]


def json_key(value: Any) -> str:
    """A hashable identity of a table value."""
    import json

    return json.dumps(value, sort_keys=True, default=str)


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


_AGG: dict[str, Callable[[list[float]], Any]] = {"mean": np.mean, "max": np.max, "min": np.min}
_FIXED_UNITS = {"t_end": "s", "wall_s": "s", "repeat": "-", "cell": "-"}


def unit_of(column: str) -> str | None:
    """The unit of a results column (a metric, or a swept dotted config key), from the
    docstrings and field descriptions ("[s]"), or None when it has none."""
    import re

    from ..metrics import Metrics

    if column in _FIXED_UNITS:
        return _FIXED_UNITS[column]
    doc = Metrics.__doc__ or ""
    m = re.search(rf"^\s*{re.escape(column)}:(.*?)(?=^\s*\w+:|\Z)", doc, re.S | re.M)
    if m:
        found = re.findall(r"\[([^\]]+)\]", m.group(1))
        return found[-1] if found else "-"
    return _config_unit(column)


def _config_unit(dotted: str) -> str | None:
    import re

    from pydantic import BaseModel

    from ..config.schema import experiment_model
    from ..plugins import LIST_REGISTRIES, REGISTRIES

    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):  # a plug-in section: the key in any of its kinds
        section = ".".join(parts[:i])
        registry = REGISTRIES.get(section) or LIST_REGISTRIES.get(section)
        if registry is not None and i < len(parts):
            for item in registry.describe():
                for k in item["keys"]:
                    if k["key"] == parts[i]:
                        found = re.findall(r"\[([^\]]+)\]", k["description"])
                        if found:
                            return found[-1]
            return None
    model: Any = experiment_model()
    description = None
    for part in parts:
        fields = getattr(model, "model_fields", None)
        if not fields or part not in fields:
            return None
        field = fields[part]
        description = field.description or ""
        nxt = field.annotation
        for arg in getattr(nxt, "__args__", ()) or ():
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                nxt = arg
        model = nxt if isinstance(nxt, type) and issubclass(nxt, BaseModel) else None
    found = re.findall(r"\[([^\]]+)\]", description or "")
    return found[-1] if found else None


def _label(column: str) -> str:
    unit = unit_of(column)
    return f"{column} [{unit}]" if unit else column


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def _short_list(value: Any) -> str:
    text = json_key(list(value))
    return text if len(text) <= 40 else text[:37] + "..."


def _matches(cell: Any, wanted: str) -> bool:
    """``--where`` equality: numbers as numbers (1 finds 1.0), a list as a YAML list of the
    same length whose items match (``[4000, 4000]``), anything else as text."""
    if isinstance(cell, (list, tuple)):
        import yaml

        try:
            items = yaml.safe_load(wanted)
        except yaml.YAMLError:
            return False
        if not isinstance(items, list) or len(items) != len(cell):
            return False
        return all(_matches(c, json_key(w) if not isinstance(w, str) else w)
                   for c, w in zip(cell, items, strict=True))  # fmt: skip
    number = _number(cell)
    if number is not None:
        try:
            target = float(wanted)
        except ValueError:
            return False
        return math.isclose(number, target, rel_tol=1e-12, abs_tol=0.0) or number == target
    return str(cell) == wanted


def _swept(columns: list[str]) -> list[str]:
    """``config`` and the swept keys: the columns before ``repeat``."""
    return columns[: columns.index("repeat")] if "repeat" in columns else ["config"]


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
    from matplotlib.colors import LogNorm
    from matplotlib.figure import Figure

    out = Path(out)
    rows = _load(out)
    if not rows:
        raise SweepError(f"{out}: the results table is empty")
    columns = list(rows[0])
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
    for item in where or []:
        key, sep, value = item.partition("=")
        if not sep or key not in columns:
            raise SweepError(f"--where {item!r}: expected COLUMN=VALUE with a column of {out}")
        rows = [r for r in rows if _matches(r[key], value)]
        if not rows:
            raise SweepError(f"--where {item!r} leaves no rows")
    shown = {x, y, by}
    over = [
        k for k in _swept(columns) if k not in shown and len({json_key(r[k]) for r in rows}) > 1
    ]
    if over and agg is None:
        counts = ", ".join(f"{k} ({len({json_key(r[k]) for r in rows})} values)" for k in over)
        raise SweepError(
            f"the plot would combine cells over {counts}: pin each with --where KEY=VALUE, "
            "or combine them with --agg mean|max|min"
        )
    repeats = len({r.get("repeat") for r in rows})
    combine = _AGG[agg or "mean"]
    notes = []
    if over:
        notes.append(f"{agg} over {', '.join(over)}")
    if repeats > 1:
        notes.append(f"mean of {repeats} repeats" if not over else f"{repeats} repeats")
    note = f" ({'; '.join(notes)})" if notes else ""
    groups = _ordered([r[by] for r in rows]) if by else [None]
    xs = _ordered([r[x] for r in rows])
    ys = _ordered([r[y] for r in rows]) if y else [None]

    def cell_value(g, xv, yv) -> tuple[float, int]:
        """The combined metric of the ok cells at a point, and how many cells there failed."""
        here = [
            r
            for r in rows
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
            return float(combine([float(np.mean(v)) for v in per.values()])), failed
        return float(np.mean([float(r[metric]) for r in ok])), failed

    panels = len(groups) if y else 1
    # A heatmap's panel widens with its columns (about 0.55 in per printed value), so the
    # values never overlap; lines keep 5.2 in.
    panel_width = max(5.2, 0.58 * len(xs) + 1.6) if y else 5.2
    fig = Figure(
        figsize=(panel_width * panels + 1, 4.2 if y is None else max(4.2, 0.4 * len(ys) + 2.2))
    )
    axes = fig.subplots(1, panels, squeeze=False)
    values = [
        float(r[metric]) for r in rows if r["status"] == "ok" and _number(r[metric]) is not None
    ]
    log_metric = _spans_decades(values)
    if y is None:
        ax = axes[0][0]
        for g in groups:
            pts = [(xv, *cell_value(g, xv, None)) for xv in xs]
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
        ax.set_xlabel(_label(x))
        ax.set_ylabel(_label(metric))
        ax.set_title(f"{metric}{note}", fontsize=9)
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
            bad = np.zeros(heat.shape, dtype=int)
            for i, yv in enumerate(ys):
                for j, xv in enumerate(xs):
                    heat[i, j], bad[i, j] = cell_value(g, xv, yv)
            image = ax.imshow(heat, origin="lower", aspect="auto", norm=norm, cmap="viridis")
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
            ax.set_xlabel(_label(x))
            ax.set_ylabel(_label(y))
            ax.set_title(f"{by} = {g}" if by else metric, fontsize=9)
            fig.colorbar(image, ax=ax, label=_label(metric))
        fig.suptitle(f"{metric}{note} (red ×: diverged or error)", fontsize=10)
    fig.tight_layout()
    name = f"sweep-{metric}-{x}" + (f"-{y}" if y else "") + (f"-by-{by}" if by else "")
    name += "".join(f"-{w}" for w in where or []) + (f"-{agg}" if over else "") + ".png"
    return fig, name.replace("/", "_")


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

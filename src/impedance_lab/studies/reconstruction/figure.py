"""The study's figure: IAC/DAC SSE(f_e) against each swept parameter, at both rates."""

from __future__ import annotations

import io
import math
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .collect import study_defaults, x_of
from .criterion import CROSS, PARAMETERS, RATES, RATIO_BAND, Explanation, paper_ratio

__all__ = ["plot"]

_COLOURS = {RATES[0]: "tab:blue", RATES[1]: "tab:orange"}


def _positions(ax, items: list[Explanation]) -> tuple[list[Explanation], list[float]]:
    """Items in plotting order and their abscissae; sets the axis' scale or ticks."""
    from matplotlib.ticker import NullFormatter

    xs: list[Any] = [e.x for e in items]
    if any(isinstance(x, str) for x in xs):
        labels = list(dict.fromkeys(str(x) for x in xs))
        ax.set_xticks(range(len(labels)), labels, fontsize=7)
        return items, [float(labels.index(str(x))) for x in xs]
    order = sorted(range(len(items)), key=lambda i: float(xs[i]))
    items = [items[i] for i in order]
    pos = [float(e.x) for e in items]
    positive = [p for p in pos if p > 0 and math.isfinite(p)]
    if positive and max(positive) / min(positive) >= 10:
        if min(pos) > 0:
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
        else:
            ax.set_xscale("symlog", linthresh=min(positive))
    return items, pos


def _series(ax, items: list[Explanation], pos: list[float], j: int, label: str, ls: str) -> None:
    dt = RATES[j]
    c = _COLOURS[dt]
    ok = [(p, e.rates[j]) for p, e in zip(pos, items, strict=True) if e.rates[j].ok]
    bad = [p for p, e in zip(pos, items, strict=True) if not e.rates[j].ok]
    style: dict[str, Any] = {"marker": "os"[j], "ms": 3.5 - j, "ls": ls, "color": c, "lw": 1}
    xs, ys = [p for p, _ in ok], [r.ratio for _, r in ok]
    if any(r.seeds > 1 for _, r in ok):
        ax.errorbar(xs, ys, yerr=[r.ci for _, r in ok], capsize=2, label=label, **style)
    else:
        ax.plot(xs, ys, label=label, **style)
    if bad:
        ax.plot(bad, [1.2] * len(bad), "x", color="red", ms=6)


def _bands(ax, defaults: Explanation) -> None:
    for j, dt in enumerate(RATES):
        c, target = _COLOURS[dt], paper_ratio(dt)
        ax.axhspan(target - RATIO_BAND, target + RATIO_BAND, color=c, alpha=0.12, lw=0)
        ax.axhline(target, color=c, lw=0.6, ls=":")
        ax.axhline(defaults.rates[j].ratio, color=c, lw=0.6, ls="--")


def _panel(ax, param: str, items: list[Explanation], defaults: Explanation) -> None:
    """One parameter (crossed: one line per value of its first key)."""
    keys = param.split(CROSS)
    groups: dict[str, list[Explanation]] = defaultdict(list)
    for e in items:
        groups[str(e.value[0]) if len(keys) > 1 else ""].append(e)
    ours = study_defaults()
    if len(keys) == 1 and param in ours:  # ours, at its own value
        v = ours[param]
        groups[""].insert(0, Explanation(param, v, x_of(param, v), defaults.rates, (v,) * 2))
    _bands(ax, defaults)
    for g, (name, members) in enumerate(groups.items()):
        members, pos = _positions(ax, members)
        for j, dt in enumerate(RATES):
            label = f"T_s = {dt * 1e3:g} ms" + (f", {name}" if name else "")
            _series(ax, members, pos, j, label, ("-", "--", ":", "-.")[(2 * g + j) % 4])
    label, unit = _label(keys)
    ax.set_title(label, fontsize=9)
    ax.set_xlabel(f"[{unit}]" if unit != "-" else "", fontsize=8)
    ax.set_ylim(0.0, 1.25)
    ax.tick_params(labelsize=7)
    if len(keys) > 1:
        ax.legend(fontsize=6, loc="lower left")


def _label(keys: list[str]) -> tuple[str, str]:
    if len(keys) == 1:
        return PARAMETERS[keys[0]]
    names = [PARAMETERS[k][0] for k in keys]
    return " × ".join(names), PARAMETERS[keys[-1]][1]


def plot(explanations: Sequence[Explanation], path: str | Path) -> Path:
    """IAC/DAC SSE(f_e) against each swept parameter (and each crossing), at both rates, with
    Table 1's ratios ±:data:`RATIO_BAND` as bands; a diverged cell is a red × at the top.
    Written atomically."""
    from matplotlib.figure import Figure

    from ...outputs import write_bytes_atomic

    defaults = explanations[0]
    by_param: dict[str, list[Explanation]] = defaultdict(list)
    for e in explanations[1:]:
        by_param[e.parameter].append(e)
    params = [p for p in PARAMETERS if p in by_param]
    params += sorted(p for p in by_param if CROSS in p)
    cols = 4
    nrows = math.ceil(len(params) / cols)
    fig = Figure(figsize=(4.2 * cols, 3.0 * nrows), layout="constrained")
    for panel, param in enumerate(params):
        ax = fig.add_subplot(nrows, cols, panel + 1)
        _panel(ax, param, by_param[param], defaults)
        if panel % cols == 0:
            ax.set_ylabel("IAC/DAC SSE(f_e)", fontsize=8)
        if panel == 0:
            ax.legend(fontsize=7, loc="lower left")
    fig.suptitle(
        "IAC/DAC SSE(f_e), one parameter at a time and crossed with the discretization rules; "
        f"bands: Table 1's {paper_ratio(RATES[0]):.3f} (1 ms) and {paper_ratio(RATES[1]):.3f} "
        f"(2 ms) ± {RATIO_BAND}; thin dashed: ours; red ×: diverged; bars: 95 % CI over seeds",
        fontsize=10,
    )
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    path = Path(path)
    write_bytes_atomic(path, buf.getvalue())
    return path

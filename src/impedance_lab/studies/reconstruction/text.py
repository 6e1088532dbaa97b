"""The study's text for the docs, generated from its results: the criterion, the verdict,
the fit of Table 1's force magnitude, and the size of the study."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

from ...paper import TABLE1
from .collect import STUDIES
from .criterion import (
    CROSS,
    POSITION_FACTOR,
    RATES,
    RATIO_BAND,
    SCALING_RANGE,
    Explanation,
    paper_ratio,
)

__all__ = [
    "FIT_CELL",
    "criterion_markdown",
    "fit_force",
    "force_fit_markdown",
    "overrides_of",
    "size_markdown",
    "verdict_markdown",
]

_PAPER_LAMBDA2 = 0.15  # λ₂ as printed [m/(N·s²)]
#: The cell of Table 1 that F is fitted to: (controller, T_s [s]).
FIT_CELL = ("dac", 0.001)


def _ms(dt: float) -> str:
    return f"{dt * 1e3:g} ms"


def criterion_markdown() -> str:
    """The criterion, stated before any result (numbers from the study's constants)."""
    d, i = (TABLE1[(c, RATES[0])]["sse_force"] for c in ("dac", "iac"))
    s = [TABLE1[(c, RATES[0])]["sse_force"] / TABLE1[(c, RATES[1])]["sse_force"]
         for c in ("dac", "iac")]  # fmt: skip
    d2, i2 = (TABLE1[(c, RATES[1])]["sse_force"] for c in ("dac", "iac"))
    return (
        f"An explanation counts only if, at both T_s = {_ms(RATES[0])} and {_ms(RATES[1])}:\n"
        f"1. IAC/DAC SSE(f_e) is within ±{RATIO_BAND:g} of Table 1's ({i:g}/{d:g} = "
        f"{paper_ratio(RATES[0]):.3f}, {i2:g}/{d2:g} = {paper_ratio(RATES[1]):.3f});\n"
        f"2. SSE(y) of each controller stays within ×{POSITION_FACTOR:g} of ours (no force "
        "bought with position);\n"
        f"3. SSE(f_e) keeps its 1/T_s scaling: {_ms(RATES[0])} / {_ms(RATES[1])} within "
        f"{SCALING_RANGE[0]:g}–{SCALING_RANGE[1]:g} for each controller (Table 1: "
        f"{s[0]:.2f} DAC, {s[1]:.2f} IAC).\n"
    )


def size_markdown() -> str:
    """How many cells each sweep of the study has (from the shipped sweep files)."""
    from ...sweep.spec import expand_cells, load_sweep

    counts, seeds = [], 1
    for name in STUDIES:
        spec, folder = load_sweep(name)
        counts.append((name, len(expand_cells(spec, folder, check=False))))
        seeds = max(seeds, spec.repeats)
    items = ", ".join(f"`{n}` {c}" for n, c in counts)
    return (
        f"{len(counts)} sweeps, {sum(c for _, c in counts)} cells: {items}. Cells with sensor "
        f"noise are repeated over {seeds} seeds.\n"
    )


def _ratios(e: Explanation) -> str:
    return " and ".join(f"{p.ratio:.3f}" for p in e.rates)


def _name(e: Explanation) -> str:
    from .tables import value_text

    return f"`{e.parameter}` = {value_text(e)}"


def _lambda2(e: Explanation) -> float | None:
    keys = e.parameter.split(CROSS)
    if "controller.lambda2" not in keys:
        return None
    v = e.value[keys.index("controller.lambda2")] if len(keys) > 1 else e.value
    return float(v)


def _passing_lines(passing: list[Explanation]) -> list[str]:
    out = [
        f"- {_name(e)}: {_ratios(e)} at {_ms(RATES[0])} and {_ms(RATES[1])} "
        f"(Table 1: {paper_ratio(RATES[0]):.3f} and {paper_ratio(RATES[1]):.3f})."
        for e in passing
    ]
    lam = sorted({v for e in passing if (v := _lambda2(e)) is not None})
    if lam and all(_lambda2(e) is not None for e in passing):
        out.append(
            f"\nEvery passing combination has λ₂ = {lam[0]:g}–{lam[-1]:g} m/(N·s²) (of the "
            f"values swept), {lam[0] / _PAPER_LAMBDA2:.0f}–{lam[-1] / _PAPER_LAMBDA2:.0f}× the "
            "printed 0.15 read in SI: if the paper's simulation summed ∫Δf with sample k "
            "included, its λ₂ was not 0.15 m/(N·s²)."
        )
    return out


def _readings_lines(rows: Sequence[Explanation]) -> list[str]:
    """One line per reading of λ₂'s unit in the table: its SI value(s), ratios, verdict."""
    defaults = rows[0]
    out = []
    for e in rows[1:]:
        if not e.parameter.endswith("lambda2_reading"):
            continue
        one, two = ({k: v for k, v in d.items() if k != "controller.integral_rule"}
                    for d in e.values)  # fmt: skip
        keys = [
            f"{k.removeprefix('controller.')} = {one[k]:g}"
            + (f" / {two[k]:g}" if two[k] != one[k] else "")
            for k in one
        ]
        ratio = (
            _ratios(e)
            if all(p.ok for p in e.rates)
            else "; ".join(p.reason or f"{p.ratio:.3f}" for p in e.rates)
        )
        verdict = "passes" if not e.failures(defaults) else "fails"
        rule = f" with the {e.value[0]} rule" if CROSS in e.parameter else ""
        out.append(f"- {e.value if not rule else e.value[1]}{rule} "
                   f"({', '.join(keys) or 'λ₂ = 0.15'}): {ratio}; {verdict}.")  # fmt: skip
    return out


def _nearest(rows: Sequence[Explanation]) -> Explanation:
    defaults = rows[0]

    def key(e: Explanation) -> tuple[bool, float]:
        other = [f for f in e.failures(defaults) if not f.startswith("ratio ")]
        return (bool(other), e.miss())

    return min(rows[1:], key=key)


def verdict_markdown(rows: Sequence[Explanation]) -> str:
    """The verdict, from the conclusion table's rows (ours first)."""
    defaults = rows[0]
    passing = [e for e in rows[1:] if not e.failures(defaults)]
    single = [e for e in passing if CROSS not in e.parameter]
    lines = [f"Ours: IAC/DAC SSE(f_e) {_ratios(defaults)} at {_ms(RATES[0])} and "
             f"{_ms(RATES[1])}.\n"]  # fmt: skip
    if passing:
        lines.append(f"**{len(passing)} of the table's candidates pass at both rates:**\n")
        lines += _passing_lines(passing)
    else:
        e = _nearest(rows)
        lines.append(f"**Nothing passes at both rates.** The nearest: {_name(e)}, {_ratios(e)}.")
    readings = _readings_lines(rows)
    if readings:
        lines.append("\n**The readings of λ₂'s unit** (the printed 0.15 converted to SI; ratios "
                     f"at {_ms(RATES[0])} and {_ms(RATES[1])}):\n")  # fmt: skip
        lines += readings
        reads = [e for e in rows[1:] if e.parameter.endswith("lambda2_reading")]
        if passing and all(e.failures(defaults) for e in reads):
            lines.append("\nNo reading of the printed unit passes, with any rule: none "
                         "supplies the factor.")  # fmt: skip
    lines.append(
        "\n**What changed:** "
        + (
            "the earlier conclusion, *no single choice passes at both rates*, still holds for "
            "single choices, but no longer for the study: a discretization rule crossed with "
            "λ₂ passes."
            if passing and not single
            else "a single choice now passes at both rates."
            if single
            else "nothing: no single choice, and no crossing swept, passes at both rates."
        )
    )
    for j, dt in enumerate(RATES):
        alone = [e for e in rows[1:] if e.passes_at(j, defaults) and e.failures(defaults)]
        if alone:
            names = "; ".join(f"{_name(e)} ({e.rates[j].ratio:.3f})" for e in alone)
            lines.append(f"\nAt {_ms(dt)} only (ratio and SSE(y) there): {names}.")
    return "\n".join(lines) + "\n"


def overrides_of(e: Explanation) -> list[str]:
    """``KEY=VALUE`` overrides that set what ``e`` changes (a swept key or a crossing)."""
    keys = e.parameter.split(CROSS)
    values = e.value if len(keys) > 1 else [e.value]
    return [f"{k}={json.dumps(v)}" for k, v in zip(keys, values, strict=True)]


def _sse(controller: str, dt: float, force: float, overrides: Sequence[str]) -> dict[str, Any]:
    from ...runner import run_config

    keys = [o for o in overrides if controller == "iac" or _dac_has(o)]
    run = run_config(
        f"paper/{controller}_1ms",
        [f"simulation.dt={dt}", f"task.force.magnitude={force!r}", *keys],
    )
    if run.result.status != "ok":
        return {"status": run.result.status, "sse_force": math.nan}
    return {"status": "ok", "sse_force": run.metrics.sse_force}


def _dac_has(override: str) -> bool:
    return override.split("=")[0] in ("controller.adaptation_rule",) or not override.startswith(
        "controller."
    )


def fit_force(overrides: Sequence[str] = (), reference: float = 50.0) -> dict[str, Any]:
    """Fit the unprinted force magnitude F to Table 1's :data:`FIT_CELL`, predict the others.

    SSE(f_e) of the DAC at ``reference`` N gives F = reference·√(Table 1 / ours) (the error
    scales with F on a linear wall); all four cells are then run at that F.

    Args:
        overrides: ``KEY=VALUE`` for the IAC (and the DAC where it has the key).
        reference: The F [N] of the first run.

    Returns:
        ``{"F": fitted F [N], "cells": {(controller, dt): SSE(f_e) at F [N²]}}``.
    """
    controller, dt = FIT_CELL
    first = _sse(controller, dt, reference, overrides)["sse_force"]
    force = round(reference * math.sqrt(TABLE1[FIT_CELL]["sse_force"] / first), 4)
    cells = {
        (c, t): _sse(c, t, force, overrides)["sse_force"] for t in RATES for c in ("dac", "iac")
    }
    return {"F": force, "cells": cells}


def force_fit_markdown(fits: Sequence[tuple[str, dict[str, Any]]]) -> str:
    """One row per fit: its F and each cell's SSE(f_e) against Table 1's (as a ratio)."""
    cols = [(c, t) for t in RATES for c in ("dac", "iac")]
    head = "| reconstruction | F fitted to DAC 1 ms [N] | " + " | ".join(
        f"{c.upper()} {_ms(t)} (Table 1 {TABLE1[(c, t)]['sse_force']:g})" for c, t in cols
    )
    out = [head + " | IAC/DAC 1 ms; 2 ms |", "|---" * (len(cols) + 3) + "|"]
    for name, fit in fits:
        sse = fit["cells"]
        cells = " | ".join(f"{sse[k]:.2f} (×{sse[k] / TABLE1[k]['sse_force']:.2f})" for k in cols)
        ratios = "; ".join(f"{sse[('iac', t)] / sse[('dac', t)]:.3f}" for t in RATES)
        out.append(f"| {name} | {fit['F']:g} | {cells} | {ratios} |")
    return "\n".join(out) + "\n"

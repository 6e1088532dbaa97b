"""The conclusion table: which explanations it shows, as Markdown, and read back."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from .collect import DEFAULT_STUDY, READINGS, changes, x_of
from .criterion import CROSS, RATES, Explanation, RatePair, paper_ratio

__all__ = [
    "TableRow",
    "cell_label",
    "conclusion",
    "markdown_table",
    "parse_table",
    "selector",
    "value_text",
]

_AND = " & "  # joins a crossed explanation's value texts
_HEAD = "| parameter | value | IAC/DAC SSE(f_e) 1 ms"


def _rank(e: Explanation, defaults: Explanation) -> tuple[bool, float]:
    other = [f for f in e.failures(defaults) if not f.startswith("ratio ")]
    return (bool(other), e.miss())


def conclusion(explanations: Sequence[Explanation]) -> list[Explanation]:
    """Ours, then per parameter its value nearest to passing, then every reading of λ₂'s unit
    (ours, the forward rule), then every other value that passes the criterion, then per parameter and rate the value that meets the criterion's
    ratio and SSE(y) at that rate alone (nearest Table 1's ratio there), if any.

    "Nearest to passing": among the values that keep SSE(y) and the 1/T_s scaling within the
    criterion, the one whose worse ratio is nearest Table 1's (:meth:`Explanation.miss`); if
    no value keeps them, the nearest ratio among all.
    """
    defaults = explanations[0]
    best: dict[str, Explanation] = {}
    for e in explanations[1:]:
        if e.parameter not in best or _rank(e, defaults) < _rank(best[e.parameter], defaults):
            best[e.parameter] = e
    rows = [defaults, *best.values()]
    rows += [e for e in explanations[1:] if e.parameter == "lambda2_reading" and e not in rows]
    rows += [e for e in explanations[1:] if not e.failures(defaults) and e not in rows]
    for j, dt in enumerate(RATES):  # values that reproduce one column only
        for parameter in best:
            alone = [
                e for e in explanations[1:] if e.parameter == parameter and e.passes_at(j, defaults)
            ]
            if alone:
                pick = min(alone, key=lambda e: abs(e.rates[j].ratio - paper_ratio(dt)))
                if pick not in rows:
                    rows.append(pick)
    return rows


def _text(key: str, value: Any) -> str:
    """One key's value as the table prints it."""
    if key.endswith("lambda2_reading"):
        return str(value)
    x = x_of(key, value)
    if key == "environment.sensor_faults":
        return f"{x:g} Hz"
    if key == "controller.gamma":
        return f"×{x:g}"
    if isinstance(value, list) and key != "initial_state.q":
        return f"{value[0]:g}"
    if isinstance(x, str):
        return x
    return f"{value:g}" if isinstance(value, float) else str(value)


def value_text(e: Explanation) -> str:
    """The value column of ``e``'s row."""
    if e.parameter == "default":
        return "—"
    if e.parameter == "noise_density":
        return f"σ = {e.values[0]:g} / {e.values[1]:g} N"
    if CROSS in e.parameter:
        keys = e.parameter.split(CROSS)
        return _AND.join(_text(k, v) for k, v in zip(keys, e.value, strict=True))
    return _text(e.parameter, e.value)


def _ratio_text(p: RatePair) -> str:
    if not p.ok:
        return p.reason
    return f"{p.ratio:.6f}" + (f" ± {p.ci:.6f}" if p.seeds > 1 else "")


def _columns(e: Explanation, defaults: Explanation) -> tuple[list[str], str, str]:
    if not all(p.ok for p in e.rates):
        return ["—", "—"], "—", "—"
    sse = [f"{p.sse_force[0]:.2f} / {p.sse_force[1]:.2f}" for p in e.rates]
    pos = "; ".join(
        " / ".join(f"{p.sse_position[i] / r.sse_position[i]:.2f}" for i in range(2))
        for p, r in zip(e.rates, defaults.rates, strict=True)
    )
    return sse, pos, f"{e.scaling(0):.2f} / {e.scaling(1):.2f}"


def markdown_table(rows: Iterable[Explanation], defaults: Explanation) -> str:
    """The conclusion table (ratios to 1e-6, noisy cells as mean ± 95 % CI half-width)."""
    head = (
        f"{_HEAD} (paper 0.813) | 2 ms (paper 0.821) "
        "| SSE(f_e) DAC / IAC 1 ms (paper 56.11 / 45.61) | 2 ms (paper 27.65 / 22.71) "
        "| SSE(y) ×ours DAC / IAC 1 ms; 2 ms | 1 ms/2 ms SSE(f_e) DAC / IAC | verdict |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for e in rows:
        label = "ours (defaults)" if e.parameter == "default" else f"`{e.parameter}`"
        fails = e.failures(defaults)
        sse, pos, scale = _columns(e, defaults)
        verdict = "**passes**" if not fails else "fails: " + "; ".join(fails)
        lines.append(
            f"| {label} | {value_text(e)} | {_ratio_text(e.rates[0])} | "
            f"{_ratio_text(e.rates[1])} | {sse[0]} | {sse[1]} | {pos} | {scale} | {verdict} |"
        )
    return head + "\n".join(lines) + "\n"


@dataclass(frozen=True)
class TableRow:
    """One row of a conclusion table as printed (the docs), read back.

    Attributes:
        parameter: The swept key (``default`` for ours).
        value: The value column's text.
        ratios: Per rate, (ratio, CI half-width) as printed (NaN if the cell did not finish).
    """

    parameter: str
    value: str
    ratios: tuple[tuple[float, float], ...]


def _read_ratio(text: str) -> tuple[float, float]:
    parts = text.replace("±", " ").split()
    try:
        return float(parts[0]), (float(parts[1]) if len(parts) > 1 else 0.0)
    except (ValueError, IndexError):
        return math.nan, math.nan


def parse_table(markdown: str) -> list[TableRow]:
    """The rows of every conclusion table (:func:`markdown_table`) in ``markdown``."""
    rows, inside = [], False
    for line in markdown.splitlines():
        if line.startswith(_HEAD):
            inside = True
            continue
        if not inside or line.startswith("|---"):
            continue
        if not line.startswith("|"):
            inside = False
            continue
        cols = [c.strip() for c in line.strip().strip("|").split("|")]
        parameter = "default" if cols[0].startswith("ours") else cols[0].strip("`")
        rows.append(TableRow(parameter, cols[1], (_read_ratio(cols[2]), _read_ratio(cols[3]))))
    return rows


def _parts(changed: dict[str, Any]) -> frozenset[tuple[str, str]]:
    return frozenset((k, _text(k, v)) for k, v in changed.items())


def cell_label(study: str, values: dict[str, Any]) -> tuple[str, str]:
    """(parameter, value text as :func:`markdown_table` prints it) of one cell of ``study``."""
    changed = changes(values)
    if not changed:
        return "default", "—"
    keys = list(changed)
    e = Explanation(CROSS.join(keys), list(changed.values()) if len(keys) > 1 else changed[keys[0]],
                    0.0, (), ())  # fmt: skip
    return e.parameter, value_text(e)


def _wanted(rows: Iterable[TableRow]) -> dict[float, list[frozenset[tuple[str, str]]]]:
    """Per T_s, the (key, value text) sets of the cells behind ``rows``."""
    out: dict[float, list[frozenset[tuple[str, str]]]] = {dt: [] for dt in RATES}
    for r in rows:
        keys = r.parameter.split(CROSS)
        texts = r.value.split(_AND)
        if r.parameter == "noise_density":
            a, b = r.value.removeprefix("σ = ").removesuffix(" N").split(" / ")
            key = "environment.sensor.noise_std"
            for dt, s in zip(RATES, (a, b), strict=True):
                out[dt].append(frozenset({(key, f"{float(s):g}")}))
            continue
        if keys[-1] == "lambda2_reading":
            rest = {(k, t) for k, t in zip(keys[:-1], texts[:-1], strict=True)}
            for dt in RATES:
                out[dt].append(frozenset(rest | _parts(READINGS[texts[-1]][dt])))
            continue
        for dt in RATES:
            out[dt].append(frozenset(zip(keys, texts, strict=True)))
    return out


def selector(rows: Iterable[TableRow]) -> Callable[[str, str, dict[str, Any], int], bool]:
    """A :func:`.run_subset` filter keeping the cells behind ``rows`` (and the defaults): a
    cell is kept when what it changes is part of what a row changes (the other controller's
    cell of a crossed row changes only the keys it has)."""
    wanted = _wanted(list(rows))

    def keep(study: str, config: str, values: dict[str, Any], repeat: int) -> bool:
        changed = changes(values)
        if not changed:
            return study == DEFAULT_STUDY
        parts = _parts(changed)
        return any(parts <= w for w in wanted[float(values["simulation.dt"])])

    return keep

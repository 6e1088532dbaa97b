"""The reconstruction study: does any unstated choice bring back Table 1's IAC force advantage?

Table 1 gives the IAC an SSE(f_e) 0.81 (1 ms) and 0.82 (2 ms) of the DAC's; with our
reconstruction both controllers give the same. The ``reconstruction_sensitivity*`` sweeps vary
one reconstructed quantity at a time at T_s = 1 and 2 ms; this module pairs their cells into
IAC/DAC ratios, applies the criterion and draws the figure. An explanation counts only if, at
**both** rates (:data:`RATES`):

1. the IAC/DAC SSE(f_e) ratio is within ±:data:`RATIO_BAND` of Table 1's
   (45.61/56.11 = 0.813 at 1 ms, 22.71/27.65 = 0.821 at 2 ms);
2. SSE(y) of each controller is within ×:data:`POSITION_FACTOR` of ours with the defaults
   (no force bought with position);
3. SSE(f_e) keeps its 1/T_s scaling: SSE(f_e, 1 ms) / SSE(f_e, 2 ms) within
   :data:`SCALING_RANGE` for each controller (Table 1: 2.03 DAC, 2.01 IAC; ours 2.00).

Cells with sensor noise are repeated over seeds; their ratio is the mean over seeds of the
per-seed ratio (both controllers see the same noise sequence for a given seed), with a 95 %
Student-t confidence interval; the criterion is applied to the mean.

Run everything (resumable, the compiled engine, Dask), print the conclusion table and write the
figure::

    python -m impedance_lab.studies.reconstruction --out runs/recon [--workers 2] \\
        [--figure src/impedance_lab/studies/figures/reconstruction_sensitivity.png --force]

The tables ``OUT/conclusion.md`` and ``OUT/all.md`` are rewritten from the results (as a
resumed sweep rewrites its results table); the figure is never overwritten without ``--force``
(a free name beside it is used instead).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..paper import TABLE1
from .reconstruction_choices import axes as reconstruction_axes

__all__ = [
    "DEFAULT_STUDY",
    "PARAMETERS",
    "POSITION_FACTOR",
    "RATES",
    "RATIO_BAND",
    "SCALING_RANGE",
    "STUDIES",
    "Explanation",
    "RatePair",
    "TableRow",
    "cell_label",
    "collect",
    "conclusion",
    "main",
    "markdown_table",
    "paper_ratio",
    "parse_table",
    "plot",
    "read_study_rows",
    "run_studies",
    "run_subset",
    "selector",
]

#: The sweeps of this study, by shipped name; the first holds the default cells.
STUDIES = (
    "reconstruction_sensitivity",
    "reconstruction_sensitivity_iac",
    "reconstruction_sensitivity_lambda2",
    "reconstruction_sensitivity_dac",
    "reconstruction_sensitivity_noise",
    "reconstruction_sensitivity_lowpass",
    "reconstruction_sensitivity_rules_iac",
    "reconstruction_sensitivity_rules_dac",
)
DEFAULT_STUDY = STUDIES[0]
#: The two sample periods of Table 1 [s].
RATES = (0.001, 0.002)
#: Half-width of the accepted band around Table 1's IAC/DAC SSE(f_e) ratio [-].
RATIO_BAND = 0.05
#: SSE(y) of each controller must stay within this factor of ours with the defaults [-].
POSITION_FACTOR = 1.3
#: Accepted SSE(f_e, 1 ms) / SSE(f_e, 2 ms) for each controller (1/T_s scaling: 2) [-].
SCALING_RANGE = (1.8, 2.2)
#: Swept key -> (label, unit): the axes of the table of reconstruction choices
#: (:data:`.reconstruction_choices.CHOICES`), which lists every choice and every axis.
PARAMETERS: dict[str, tuple[str, str]] = reconstruction_axes()
_PAPER_GAMMA0 = 0.02  # Γ₁₁ of the paper, to express a swept Γ as a factor


def paper_ratio(dt: float) -> float:
    """Table 1's IAC/DAC SSE(f_e) at T_s = ``dt`` [s] (0.813 at 1 ms, 0.821 at 2 ms) [-]."""
    return TABLE1[("iac", dt)]["sse_force"] / TABLE1[("dac", dt)]["sse_force"]


@dataclass(frozen=True)
class RatePair:
    """Both controllers at one sample period, for one explanation.

    Attributes:
        dt: T_s [s].
        ok: Every cell (both controllers, every seed) finished without diverging.
        ratio: IAC/DAC SSE(f_e), mean over seeds [-] (NaN if not ok).
        ci: Half-width of the ratio's 95 % confidence interval [-] (0 for one seed).
        seeds: Number of seeds averaged.
        sse_force: (DAC, IAC) SSE(f_e), mean over seeds [N²].
        sse_position: (DAC, IAC) SSE(y), mean over seeds [m²].
        reason: Why a cell did not finish (empty when ok).
    """

    dt: float
    ok: bool
    ratio: float
    ci: float
    seeds: int
    sse_force: tuple[float, float]
    sse_position: tuple[float, float]
    reason: str = ""


@dataclass(frozen=True)
class Explanation:
    """One candidate: one swept parameter at one value, at both rates.

    Attributes:
        parameter: The swept key (``"default"`` for ours; ``"noise_density"`` pairs σ at
            1 ms with σ/√2 at 2 ms).
        value: The swept value (at 1 ms), as in the sweep file.
        x: Its plotted abscissa (a number, or a label for a categorical value).
        rates: One :class:`RatePair` per entry of :data:`RATES`.
        values: Per rate, the swept value that rate's cells use.
    """

    parameter: str
    value: Any
    x: float | str
    rates: tuple[RatePair, ...]
    values: tuple[Any, ...]

    def scaling(self, which: int) -> float:
        """SSE(f_e, 1 ms) / SSE(f_e, 2 ms) of the DAC (``which`` 0) or the IAC (1) [-]."""
        a, b = self.rates
        return a.sse_force[which] / b.sse_force[which]

    def failures(self, defaults: Explanation) -> list[str]:
        """The criteria this explanation misses (empty: it passes), each with its numbers."""
        out = []
        for pair in self.rates:
            if not pair.ok:
                out.append(f"{pair.dt * 1e3:g} ms: {pair.reason or 'did not finish'}")
        if out:
            return out
        for pair, ref in zip(self.rates, defaults.rates, strict=True):
            ms = f"{pair.dt * 1e3:g} ms"
            target = paper_ratio(pair.dt)
            if abs(pair.ratio - target) > RATIO_BAND:
                out.append(
                    f"ratio {pair.ratio:.3f} at {ms} (paper {target:.3f}, off by "
                    f"{abs(pair.ratio - target):.3f})"
                )
            for i, name in enumerate(("DAC", "IAC")):
                f = pair.sse_position[i] / ref.sse_position[i]
                if not 1.0 / POSITION_FACTOR <= f <= POSITION_FACTOR:
                    out.append(f"{name} SSE(y) ×{f:.2f} at {ms}")
        for i, name in enumerate(("DAC", "IAC")):
            s = self.scaling(i)
            if not SCALING_RANGE[0] <= s <= SCALING_RANGE[1]:
                out.append(f"{name} SSE(f_e) 1 ms/2 ms = {s:.2f}")
        return out

    def passes_at(self, j: int, defaults: Explanation) -> bool:
        """Whether the ratio and both SSE(y) meet the criterion at ``RATES[j]`` alone."""
        pair, ref = self.rates[j], defaults.rates[j]
        if not pair.ok or abs(pair.ratio - paper_ratio(pair.dt)) > RATIO_BAND:
            return False
        return all(
            1.0 / POSITION_FACTOR <= pair.sse_position[i] / ref.sse_position[i] <= POSITION_FACTOR
            for i in range(2)
        )

    def miss(self) -> float:
        """The larger distance of the two ratios from Table 1's [-] (inf if a cell failed)."""
        if not all(p.ok for p in self.rates):
            return math.inf
        return max(abs(p.ratio - paper_ratio(p.dt)) for p in self.rates)


# --------------------------------------------------------------------------- reading rows
def _parse(value: Any) -> Any:
    """A swept value as the sweep file gives it (vectors are stored as JSON text)."""
    if isinstance(value, str) and value[:1] in "[{":
        return json.loads(value)
    return value


def _x(parameter: str, value: Any) -> float | str:
    if parameter == "controller.gamma":
        return float(value[0]) / _PAPER_GAMMA0
    if parameter == "controller.K1":
        return float(value[0])
    if parameter == "environment.sensor_faults":
        return float(value[0]["cutoff"]) if value else math.inf
    if parameter == "initial_state.q":
        return "ours (−π/2, π/2)" if float(value[0]) < -1.0 else "other (0, −π/2)"
    if isinstance(value, str):
        return value
    return float(value)


def _study_defaults(name: str) -> dict[str, Any]:
    """The zip row 0 of a study: its default values (grid keys have none)."""
    from ..sweep.spec import load_sweep

    spec, _ = load_sweep(name)
    return {k: v[0] for k, v in spec.zip.items()}


def _swept(name: str) -> list[str]:
    from ..sweep.spec import load_sweep

    spec, _ = load_sweep(name)
    return [k for k in (*spec.grid, *spec.zip) if k != "simulation.dt"]


def _controller(config: str) -> str:
    return "dac" if "dac" in Path(config).name else "iac"


# (parameter, value-json, controller, dt) -> {repeat: row}
_Index = dict[tuple[str, str, str, float], dict[int, dict]]


def _index(rows_by_study: dict[str, list[dict]]) -> _Index:
    index: _Index = defaultdict(dict)
    for name, rows in rows_by_study.items():
        defaults = _study_defaults(name)
        keys = _swept(name)
        for row in rows:
            values = {k: _parse(row.get(k)) for k in keys}
            changed = [(k, v) for k, v in values.items() if k not in defaults or v != defaults[k]]
            if len(changed) > 1:
                raise ValueError(f"{name}: a cell varies {len(changed)} keys; one at a time")
            if not changed and name != DEFAULT_STUDY:
                continue  # a study's own default row: the default study's is the reference
            parameter, value = changed[0] if changed else ("default", None)
            dt = float(row["simulation.dt"])
            slot = (parameter, json.dumps(value), _controller(row["config"]), dt)
            index[slot][int(row.get("repeat") or 0)] = row
    return index


def _t975(n: int) -> float:
    """Two-sided 95 % Student-t quantile for ``n`` samples (ν = n − 1) [-]."""
    from scipy.stats import t

    return float(t.ppf(0.975, n - 1))


def _pair(dt: float, dac: dict[int, dict], iac: dict[int, dict]) -> RatePair:
    seeds = sorted(set(dac) & set(iac)) if len(dac) > 1 or len(iac) > 1 else [0]
    pairs = [
        (dac[s] if len(dac) > 1 else dac[min(dac)], iac[s] if len(iac) > 1 else iac[min(iac)])
        for s in seeds
    ]
    bad = [r for p in pairs for r in p if r.get("status") != "ok"]
    if bad:
        reason = f"{_controller(bad[0]['config']).upper()} {bad[0].get('status')}"
        t_end = bad[0].get("t_end")
        if t_end is not None and isinstance(t_end, float) and math.isfinite(t_end):
            reason += f" (t = {t_end:.3f} s)"
        nan = (math.nan, math.nan)
        return RatePair(dt, False, math.nan, math.nan, len(seeds), nan, nan, reason)
    ratios = [i["sse_force"] / d["sse_force"] for d, i in pairs]
    n = len(ratios)
    mean = sum(ratios) / n
    ci = 0.0
    if n > 1:
        sd = math.sqrt(sum((r - mean) ** 2 for r in ratios) / (n - 1))
        ci = _t975(n) * sd / math.sqrt(n)

    def avg(metric: str, k: int) -> float:
        return sum(p[k][metric] for p in pairs) / n

    return RatePair(
        dt,
        True,
        mean,
        ci,
        n,
        (avg("sse_force", 0), avg("sse_force", 1)),
        (avg("sse_position", 0), avg("sse_position", 1)),
    )


def collect(rows_by_study: dict[str, list[dict]]) -> list[Explanation]:
    """Every explanation the rows hold, paired into IAC/DAC ratios at both rates.

    A parameter that only one controller has (the IAC's λ₂, the DAC's Λ, …) is paired with
    the other controller's default cell at the same T_s (from :data:`DEFAULT_STUDY`). The
    first explanation is ours (``parameter == "default"``).

    Args:
        rows_by_study: Study name -> its results rows (``results.parquet`` rows, or rows of
            :func:`run_subset`).
    """
    index = _index(rows_by_study)
    default = {
        (c, dt): index.get(("default", "null", c, dt), {}) for c in ("dac", "iac") for dt in RATES
    }
    seen: dict[tuple[str, str], None] = {}
    for parameter, value, _c, _dt in index:
        seen.setdefault((parameter, value), None)
    out: list[Explanation] = []
    for parameter, value_json in seen:
        value = json.loads(value_json)
        pairs = []
        for dt in RATES:
            dac = index.get((parameter, value_json, "dac", dt)) or default[("dac", dt)]
            iac = index.get((parameter, value_json, "iac", dt)) or default[("iac", dt)]
            if not dac or not iac:
                break
            pairs.append(_pair(dt, dac, iac))
        if len(pairs) == len(RATES):
            x = "ours" if parameter == "default" else _x(parameter, value)
            out.append(Explanation(parameter, value, x, tuple(pairs), (value,) * len(RATES)))
    out.extend(_density(index))
    out.sort(key=lambda e: e.parameter != "default")
    return out


def _density(index: _Index) -> list[Explanation]:
    """Noise of fixed density: σ at 1 ms paired with σ·√(1 ms / 2 ms) at 2 ms."""
    key = "environment.sensor.noise_std"
    sigmas = {
        dt: {float(json.loads(v)) for (p, v, _c, d) in index if p == key and d == dt}
        for dt in RATES
    }
    out = []
    for s1 in sorted(sigmas[RATES[0]]):
        density = s1 * math.sqrt(RATES[0])
        match = [
            s2 for s2 in sigmas[RATES[1]] if abs(s2 * math.sqrt(RATES[1]) / density - 1) < 2e-3
        ]
        if not match:
            continue
        pairs, values = [], []
        for dt, s in zip(RATES, (s1, match[0]), strict=True):
            v = json.dumps(s)
            pairs.append(_pair(dt, index[(key, v, "dac", dt)], index[(key, v, "iac", dt)]))
            values.append(s)
        out.append(Explanation("noise_density", s1, density, tuple(pairs), tuple(values)))
    return out


def read_study_rows(out: str | Path) -> dict[str, list[dict]]:
    """The results rows of every study run into ``out/NAME`` by :func:`run_studies`."""
    import pyarrow.parquet as pq

    rows = {}
    for name in STUDIES:
        path = Path(out) / name / "results.parquet"
        if path.is_file():
            rows[name] = pq.read_table(path).to_pylist()
    return rows


# --------------------------------------------------------------------------- running
def run_studies(
    out: str | Path, workers: int | None = None, progress: bool = True
) -> dict[str, list[dict]]:
    """Run (or resume) every study of :data:`STUDIES` into ``out/NAME``; return their rows."""
    from ..sweep import run_sweep

    rows = {}
    for name in STUDIES:
        rows[name] = run_sweep(name, Path(out) / name, workers=workers, progress=progress).rows
    return rows


def run_subset(
    select: Callable[[str, str, dict[str, Any], int], bool],
) -> dict[str, list[dict]]:
    """Run, in this process, the cells of the studies that ``select`` keeps.

    The rows have the columns of a sweep's results table (``config``, the swept keys, vectors
    as JSON text, ``repeat``, the metrics), so :func:`collect` reads them as it reads a full
    study's.

    Args:
        select: ``(study, config, values, repeat) -> keep?`` for each cell.
    """
    from ..resources import data_root
    from ..sweep.engine import run_cells
    from ..sweep.spec import expand_cells, load_sweep
    from ..sweep.table import COLUMNS_AFTER_KEYS

    out: dict[str, list[dict]] = {}
    for name in STUDIES:
        spec, folder = load_sweep(name)
        cells = [
            c
            for c in expand_cells(spec, folder, check=False)
            if select(name, c.config, c.values, c.repeat)
        ]
        done = run_cells(
            [{"index": c.index, "key": c.key, "raw": c.raw, "name": c.config} for c in cells],
            str(data_root()),
        )
        rows = []
        for cell, result in zip(cells, done, strict=True):
            row: dict[str, Any] = {"config": cell.config}
            for k, v in cell.values.items():
                row[k] = v if isinstance(v, (int, float, str)) else json.dumps(v)
            row["repeat"] = cell.repeat
            for column in COLUMNS_AFTER_KEYS:
                row.setdefault(column, result.get(column))
            rows.append(row)
        out[name] = rows
    return out


# --------------------------------------------------------------------------- the conclusion
def conclusion(explanations: Sequence[Explanation]) -> list[Explanation]:
    """Ours, then per parameter its value nearest to passing, then every other value that
    passes the criterion, then per parameter and rate the value that meets the criterion's
    ratio and SSE(y) at that rate alone (nearest Table 1's ratio there), if any.

    "Nearest to passing": among the values that keep SSE(y) and the 1/T_s scaling within the
    criterion, the one whose worse ratio is nearest Table 1's (:meth:`Explanation.miss`); if
    no value keeps them, the nearest ratio among all.
    """
    defaults = explanations[0]

    def rank(e: Explanation) -> tuple[bool, float]:
        other = [f for f in e.failures(defaults) if not f.startswith("ratio ")]
        return (bool(other), e.miss())

    best: dict[str, Explanation] = {}
    for e in explanations[1:]:
        if e.parameter not in best or rank(e) < rank(best[e.parameter]):
            best[e.parameter] = e
    rows = [defaults, *best.values()]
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


def _value_text(e: Explanation) -> str:
    if e.parameter == "default":
        return "—"
    if e.parameter == "noise_density":
        return f"σ = {e.values[0]:g} / {e.values[1]:g} N"
    if e.parameter == "environment.sensor_faults":
        return f"{e.x:g} Hz"
    if e.parameter == "initial_state.q":
        return str(e.x)
    if e.parameter in ("controller.gamma",):
        return f"×{e.x:g}"
    if isinstance(e.value, list):
        return f"{e.value[0]:g}"
    return f"{e.value:g}" if isinstance(e.value, float) else str(e.value)


def _ratio_text(p: RatePair) -> str:
    if not p.ok:
        return p.reason
    return f"{p.ratio:.6f}" + (f" ± {p.ci:.6f}" if p.seeds > 1 else "")


def markdown_table(rows: Iterable[Explanation], defaults: Explanation) -> str:
    """The conclusion table (ratios to 1e-6, noisy cells as mean ± 95 % CI half-width)."""
    head = (
        "| parameter | value | IAC/DAC SSE(f_e) 1 ms (paper 0.813) | 2 ms (paper 0.821) "
        "| SSE(f_e) DAC / IAC 1 ms (paper 56.11 / 45.61) | 2 ms (paper 27.65 / 22.71) "
        "| SSE(y) ×ours DAC / IAC 1 ms; 2 ms | 1 ms/2 ms SSE(f_e) DAC / IAC | verdict |\n"
        "|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for e in rows:
        label = "ours (defaults)" if e.parameter == "default" else f"`{e.parameter}`"
        fails = e.failures(defaults)
        if all(p.ok for p in e.rates):
            sse = [f"{p.sse_force[0]:.2f} / {p.sse_force[1]:.2f}" for p in e.rates]
            pos = "; ".join(
                " / ".join(f"{p.sse_position[i] / r.sse_position[i]:.2f}" for i in range(2))
                for p, r in zip(e.rates, defaults.rates, strict=True)
            )
            scale = f"{e.scaling(0):.2f} / {e.scaling(1):.2f}"
        else:
            sse, pos, scale = ["—", "—"], "—", "—"
        verdict = "**passes**" if not fails else "fails: " + "; ".join(fails)
        lines.append(
            f"| {label} | {_value_text(e)} | {_ratio_text(e.rates[0])} | "
            f"{_ratio_text(e.rates[1])} | {sse[0]} | {sse[1]} | {pos} | {scale} | {verdict} |"
        )
    return head + "\n".join(lines) + "\n"


@dataclass(frozen=True)
class TableRow:
    """One row of a conclusion table as printed (README), read back.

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
        if line.startswith("| parameter | value | IAC/DAC SSE(f_e) 1 ms"):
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


def cell_label(study: str, values: dict[str, Any]) -> tuple[str, str]:
    """(parameter, value text as :func:`markdown_table` prints it) of one cell of ``study``."""
    defaults = _study_defaults(study)
    changed = [
        (k, v)
        for k, v in values.items()
        if k != "simulation.dt" and (k not in defaults or v != defaults[k])
    ]
    if not changed:
        return "default", "—"
    parameter, value = changed[0]
    e = Explanation(parameter, value, _x(parameter, value), (), (value,))
    return parameter, _value_text(e)


def selector(rows: Iterable[TableRow]) -> Callable[[str, str, dict[str, Any], int], bool]:
    """A :func:`run_subset` filter keeping the cells behind ``rows`` (and the defaults)."""
    wanted = {(r.parameter, r.value) for r in rows}
    per_rate: set[tuple[str, float]] = set()  # noise of fixed density: (σ text, T_s)
    for r in rows:
        if r.parameter == "noise_density":
            a, b = r.value.removeprefix("σ = ").removesuffix(" N").split(" / ")
            per_rate |= {(f"{float(a):g}", RATES[0]), (f"{float(b):g}", RATES[1])}

    def keep(study: str, config: str, values: dict[str, Any], repeat: int) -> bool:
        parameter, text = cell_label(study, values)
        if parameter == "default":
            return study == DEFAULT_STUDY
        if parameter == "environment.sensor.noise_std":
            dt = float(values["simulation.dt"])
            if (text, dt) in per_rate:
                return True
        return (parameter, text) in wanted

    return keep


# --------------------------------------------------------------------------- the figure
def plot(explanations: Sequence[Explanation], path: str | Path) -> Path:
    """IAC/DAC SSE(f_e) against each swept parameter, at both rates, with Table 1's ratios
    ±:data:`RATIO_BAND` as bands; a diverged cell is a red × at the top. Written atomically.
    """
    import io

    from matplotlib.figure import Figure
    from matplotlib.ticker import NullFormatter

    from ..outputs import write_bytes_atomic

    defaults = explanations[0]
    by_param: dict[str, list[Explanation]] = defaultdict(list)
    for e in explanations[1:]:
        by_param[e.parameter].append(e)
    params = [p for p in PARAMETERS if p in by_param]
    ours: dict[str, Any] = {}
    for name in STUDIES:
        for k, v in _study_defaults(name).items():
            ours.setdefault(k, v)
    cols = 4
    nrows = math.ceil(len(params) / cols)
    fig = Figure(figsize=(4.2 * cols, 3.0 * nrows), layout="constrained")
    colours = {RATES[0]: "tab:blue", RATES[1]: "tab:orange"}
    for panel, param in enumerate(params):
        ax = fig.add_subplot(nrows, cols, panel + 1)
        items = list(by_param[param])
        categorical = any(isinstance(e.x, str) for e in items)
        if param in ours:  # ours, at its own value
            v = ours[param]
            items.insert(0, Explanation(param, v, _x(param, v), defaults.rates, (v,) * 2))
        xs: list[Any] = [e.x for e in items]
        if categorical:
            labels = list(dict.fromkeys(str(x) for x in xs))
            pos: list[float] = [float(labels.index(str(x))) for x in xs]
            ax.set_xticks(range(len(labels)), labels, fontsize=7)
        else:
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
        for j, dt in enumerate(RATES):
            c = colours[dt]
            target = paper_ratio(dt)
            ax.axhspan(target - RATIO_BAND, target + RATIO_BAND, color=c, alpha=0.12, lw=0)
            ax.axhline(target, color=c, lw=0.6, ls=":")
            ok = [(p, e.rates[j]) for p, e in zip(pos, items, strict=True) if e.rates[j].ok]
            bad = [p for p, e in zip(pos, items, strict=True) if not e.rates[j].ok]
            label = f"T_s = {dt * 1e3:g} ms"
            style: dict[str, Any] = {"marker": "os"[j], "ms": 3.5 - j, "ls": ("-", "--")[j]}
            if any(r.seeds > 1 for _, r in ok):
                ax.errorbar(
                    [p for p, _ in ok], [r.ratio for _, r in ok], yerr=[r.ci for _, r in ok],
                    color=c, lw=1, capsize=2, label=label, **style,
                )  # fmt: skip
            else:
                ax.plot(
                    [p for p, _ in ok], [r.ratio for _, r in ok], color=c, lw=1, label=label,
                    **style,
                )  # fmt: skip
            if bad:
                ax.plot(bad, [1.2] * len(bad), "x", color="red", ms=6)
            ax.axhline(defaults.rates[j].ratio, color=c, lw=0.6, ls="--")
        name, unit = PARAMETERS[param]
        ax.set_title(name, fontsize=9)
        ax.set_xlabel(f"[{unit}]" if unit != "-" else "", fontsize=8)
        ax.set_ylim(0.0, 1.25)
        ax.tick_params(labelsize=7)
        if panel % cols == 0:
            ax.set_ylabel("IAC/DAC SSE(f_e)", fontsize=8)
        if panel == 0:
            ax.legend(fontsize=7, loc="lower left")
    fig.suptitle(
        "IAC/DAC SSE(f_e), one parameter at a time; bands: Table 1's 0.813 (1 ms) and 0.821 "
        "(2 ms) ± 0.05; thin dashed: ours; red ×: diverged; bars: 95 % CI over 8 seeds",
        fontsize=10,
    )
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    path = Path(path)
    write_bytes_atomic(path, buf.getvalue())
    return path


# --------------------------------------------------------------------------- command line
def main(argv: list[str] | None = None) -> int:
    """``python -m impedance_lab.studies.reconstruction --out DIR``: run, tabulate, plot."""
    ap = argparse.ArgumentParser(
        prog="python -m impedance_lab.studies.reconstruction", description=__doc__.split("\n")[0]
    )
    ap.add_argument("--out", required=True, help="folder of the studies (resumed if present)")
    ap.add_argument("--workers", type=int, default=None, help="Dask workers (default: cores)")
    ap.add_argument("--figure", default=None, help="PNG path (default OUT/reconstruction.png)")
    ap.add_argument(
        "--force", action="store_true", help="overwrite the figure (else a free name beside it)"
    )
    ap.add_argument("--all", action="store_true", help="tabulate every explanation")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    from ..exceptions import ImpedanceLabError

    try:
        rows = run_studies(args.out, workers=args.workers, progress=not args.no_progress)
    except ImpedanceLabError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    explanations = collect(rows)
    defaults = explanations[0]
    table = markdown_table(explanations if args.all else conclusion(explanations), defaults)
    from ..outputs import write_text_atomic

    write_text_atomic(Path(args.out) / "conclusion.md", table)
    write_text_atomic(Path(args.out) / "all.md", markdown_table(explanations, defaults))
    print(table, end="")
    figure = Path(args.figure or Path(args.out) / "reconstruction.png")
    if not args.force:
        from ..sweep.plot import _free_name

        figure = _free_name(figure)
    figure = plot(explanations, figure)
    print(f"figure: {figure}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

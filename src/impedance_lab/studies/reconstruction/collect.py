"""The study's cells, read from its sweeps and paired into IAC/DAC explanations at both rates."""

from __future__ import annotations

import functools
import json
import math
from collections import defaultdict
from collections.abc import Callable
from itertools import combinations
from pathlib import Path
from typing import Any

from .criterion import CROSS, PARAMETERS, RATES, Explanation, RatePair

__all__ = [
    "DEFAULT_STUDY",
    "READINGS",
    "STUDIES",
    "changes",
    "collect",
    "read_study_rows",
    "run_studies",
    "run_subset",
    "slot",
    "study_defaults",
]

#: The sweeps of this study, by shipped name; the first holds the default cells.
STUDIES = (
    "reconstruction_sensitivity",
    "reconstruction_sensitivity_iac",
    "reconstruction_sensitivity_lambda2",
    "reconstruction_sensitivity_dac",
    "reconstruction_sensitivity_noise",
    "reconstruction_sensitivity_lowpass",
    "reconstruction_sensitivity_plant",
    "reconstruction_sensitivity_rules_iac",
    "reconstruction_sensitivity_rules_dac",
    "reconstruction_sensitivity_rules_cross",
    "reconstruction_sensitivity_adaptation_cross",
    "reconstruction_sensitivity_readings",
)
DEFAULT_STUDY = STUDIES[0]
_PAPER_GAMMA0 = 0.02  # Γ₁₁ of the paper, to express a swept Γ as a factor
_KGF = 9.80665  # N per kilogram-force

#: The readings of λ₂'s unit the paper leaves open (it prints 0.15 without one): name ->
#: per T_s [s], the keys that reading changes from ours (SI, m/(N·s²) = 1/kg). A length in
#: mm makes the printed 0.15 mm/(N·s²) = 1.5·10⁻⁴ SI; a force in kgf, 0.15/9.80665 SI; a
#: ∫Δf summed over samples without T_s (λ₂ Σ Δf_j) weighs eq. 20's integral by 1/T_s.
READINGS: dict[str, dict[float, dict[str, Any]]] = {
    "SI, m/(N·s²)": {dt: {} for dt in RATES},
    "lengths in mm": {dt: {"controller.lambda2": 0.00015} for dt in RATES},
    "forces in kgf": {dt: {"controller.lambda2": round(0.15 / _KGF, 7)} for dt in RATES},
    "∫Δf as a sum of samples": {
        dt: {"controller.integral_scale": round(1.0 / dt, 6)} for dt in RATES
    },
}


def _parse(value: Any) -> Any:
    """A swept value as the sweep file gives it (vectors are stored as JSON text)."""
    if isinstance(value, str) and value[:1] in "[{":
        return json.loads(value)
    return value


@functools.cache
def _spec(name: str):
    from ...sweep.spec import load_sweep

    return load_sweep(name)[0]


def study_defaults() -> dict[str, Any]:
    """Ours, for every swept key: the zip row 0 of every study (they must agree)."""
    out: dict[str, Any] = {}
    for name in STUDIES:
        for key, values in _spec(name).zip.items():
            if key in out and out[key] != values[0]:
                raise ValueError(f"{name}: zip row 0 of {key} is not ours ({out[key]!r})")
            out[key] = values[0]
    return out


def swept(name: str) -> list[str]:
    """The keys study ``name`` varies (T_s aside)."""
    spec = _spec(name)
    return [k for k in (*spec.grid, *spec.zip) if k != "simulation.dt"]


def changes(values: dict[str, Any]) -> dict[str, Any]:
    """The keys of one cell that differ from ours, in the table of choices' order."""
    defaults = study_defaults()
    order = list(PARAMETERS)
    out = {
        k: v
        for k, v in values.items()
        if k != "simulation.dt" and (k not in defaults or v != defaults[k])
    }
    return dict(sorted(out.items(), key=lambda kv: order.index(kv[0])))


def slot(changed: dict[str, Any]) -> tuple[str, str]:
    """(parameter, value as JSON) of a cell that changes ``changed`` (``default`` if none)."""
    if not changed:
        return "default", "null"
    if len(changed) == 1:
        ((k, v),) = changed.items()
        return k, json.dumps(v)
    return CROSS.join(changed), json.dumps(list(changed.values()))


def _controller(config: str) -> str:
    return "dac" if "dac" in Path(config).name else "iac"


# (parameter, value-json, controller, dt) -> {repeat: row}
_Index = dict[tuple[str, str, str, float], dict[int, dict]]


def _index(rows_by_study: dict[str, list[dict]]) -> _Index:
    index: _Index = defaultdict(dict)
    for name, rows in rows_by_study.items():
        keys = swept(name)
        for row in rows:
            changed = changes({k: _parse(row.get(k)) for k in keys})
            if not changed and name != DEFAULT_STUDY:
                continue  # a study's own default row: the default study's is the reference
            parameter, value = slot(changed)
            dt = float(row["simulation.dt"])
            index[(parameter, value, _controller(row["config"]), dt)][
                int(row.get("repeat") or 0)
            ] = row
    return index


def _t975(n: int) -> float:
    """Two-sided 95 % Student-t quantile for ``n`` samples (ν = n − 1) [-]."""
    from scipy.stats import t

    return float(t.ppf(0.975, n - 1))


def _failed(dt: float, bad: dict, seeds: int) -> RatePair:
    reason = f"{_controller(bad['config']).upper()} {bad.get('status')}"
    t_end = bad.get("t_end")
    if t_end is not None and isinstance(t_end, float) and math.isfinite(t_end):
        reason += f" (t = {t_end:.3f} s)"
    nan = (math.nan, math.nan)
    return RatePair(dt, False, math.nan, math.nan, seeds, nan, nan, reason)


def _pair(dt: float, dac: dict[int, dict], iac: dict[int, dict]) -> RatePair:
    seeds = sorted(set(dac) & set(iac)) if len(dac) > 1 or len(iac) > 1 else [0]
    pairs = [
        (dac[s] if len(dac) > 1 else dac[min(dac)], iac[s] if len(iac) > 1 else iac[min(iac)])
        for s in seeds
    ]
    bad = [r for p in pairs for r in p if r.get("status") != "ok"]
    if bad:
        return _failed(dt, bad[0], len(seeds))
    ratios = [i["sse_force"] / d["sse_force"] for d, i in pairs]
    n = len(ratios)
    mean = sum(ratios) / n
    ci = 0.0
    if n > 1:
        sd = math.sqrt(sum((r - mean) ** 2 for r in ratios) / (n - 1))
        ci = _t975(n) * sd / math.sqrt(n)

    def avg(metric: str, k: int) -> float:
        return sum(p[k][metric] for p in pairs) / n

    force = (avg("sse_force", 0), avg("sse_force", 1))
    return RatePair(dt, True, mean, ci, n, force, (avg("sse_position", 0), avg("sse_position", 1)))


def _cells(index: _Index, changed: dict[str, Any], controller: str, dt: float) -> dict:
    """The cells of ``controller`` at ``dt`` for ``changed``; a key that controller has no cell
    for (the IAC's λ₂ for the DAC) is dropped: the largest subset it has, ours at the least."""
    keys = list(changed)
    for size in range(len(keys), -1, -1):
        for subset in combinations(keys, size):
            found = index.get((*slot({k: changed[k] for k in subset}), controller, dt))
            if found:
                return found
    return {}


def x_of(parameter: str, value: Any) -> float | str:
    """The plotted abscissa of one swept value (a number, or a label if categorical)."""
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


def _explain(index: _Index, per_rate: dict[float, dict[str, Any]], parameter: str, value: Any):
    pairs = []
    for dt in RATES:
        dac, iac = (_cells(index, per_rate[dt], c, dt) for c in ("dac", "iac"))
        if not dac or not iac:
            return None
        pairs.append(_pair(dt, dac, iac))
    if CROSS in parameter:
        x = x_of(parameter.split(CROSS)[-1], value[-1])
    else:
        x = "ours" if parameter == "default" else x_of(parameter, value)
    values = tuple(per_rate[dt] for dt in RATES) if parameter.endswith("reading") else (value,) * 2
    return Explanation(parameter, value, x, tuple(pairs), values)


def collect(rows_by_study: dict[str, list[dict]]) -> list[Explanation]:
    """Every explanation the rows hold, paired into IAC/DAC ratios at both rates.

    A key that only one controller has (the IAC's λ₂, the DAC's Λ, …) is paired with the
    other controller's cell without it at the same T_s (ours, or the same rule for a crossed
    cell). The first explanation is ours (``parameter == "default"``); then one per cell
    slot, the noise of fixed density, and the readings of λ₂'s unit (:data:`READINGS`),
    alone and crossed with the ∫Δf rule.

    Args:
        rows_by_study: Study name -> its results rows (``results.parquet`` rows, or rows of
            :func:`run_subset`).
    """
    index = _index(rows_by_study)
    seen = dict.fromkeys((p, v) for p, v, _c, _dt in index)
    out: list[Explanation] = []
    for parameter, value_json in seen:
        value = json.loads(value_json)
        changed = _unslot(parameter, value)
        e = _explain(index, dict.fromkeys(RATES, changed), parameter, value)
        if e is not None:
            out.append(e)
    out.extend(_density(index))
    out.extend(_readings(index))
    out.sort(key=lambda e: e.parameter != "default")
    return out


def _unslot(parameter: str, value: Any) -> dict[str, Any]:
    if parameter == "default":
        return {}
    if CROSS in parameter:
        return dict(zip(parameter.split(CROSS), value, strict=True))
    return {parameter: value}


def _readings(index: _Index) -> list[Explanation]:
    """λ₂'s unit readings (:data:`READINGS`), with each ∫Δf rule that has their cells."""
    out = []
    for rule in ("forward", "backward", "trapezoid"):
        extra = {} if rule == "forward" else {"controller.integral_rule": rule}
        for name, per_rate in READINGS.items():
            cells = {dt: changes({**extra, **per_rate[dt]}) for dt in RATES}
            if not all(index.get((*slot(cells[dt]), "iac", dt)) or not cells[dt] for dt in RATES):
                continue
            parameter = CROSS.join([*extra, "lambda2_reading"])
            value: Any = [rule, name] if extra else name
            e = _explain(index, cells, parameter, value)
            if e is not None:
                out.append(e)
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


def run_studies(
    out: str | Path, workers: int | None = None, progress: bool = True
) -> dict[str, list[dict]]:
    """Run (or resume) every study of :data:`STUDIES` into ``out/NAME``; return their rows."""
    from ...sweep import run_sweep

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
    from ...resources import data_root
    from ...sweep.engine import run_cells
    from ...sweep.spec import expand_cells, load_sweep
    from ...sweep.table import COLUMNS_AFTER_KEYS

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

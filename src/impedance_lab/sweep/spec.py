"""A sweep file and the cells it expands to.

    configs: [paper/dac_1ms, paper/iac_1ms]     # files (relative to the sweep) or shipped names
    set: ["task.duration=1.5"]                  # optional: fixed overrides of every cell
    grid: {simulation.dt: [0.001, 0.002]}       # full factorial over dotted keys
    zip: {}                                     # keys varying together (equal-length lists)
    random: {samples: 0, seed: 0, keys: {robot.payload.mass: {low: 0, high: 5}}}
    repeats: 1                                  # replicas: every seeded stage's seed + replica
    metrics: [stability_margin]                 # optional: metrics computed on request only

Relative paths in ``set`` and swept values (URDFs, ``./plugin.py:Class`` kinds) are resolved
against the sweep file's folder. A cell is one base config with one value per swept key
(``config`` × grid × zip rows × random samples × repeats, in that order). The number of cells
is known from the lists' lengths (:func:`count_cells`) before any is built. Each base config is
validated and built once, then each grid value, zip row and random bound once against it; a
cell is the base's resolved config with those values' differences (a cell whose values change
a common part of the config, or hold a value invalid alone, is validated whole). A bad cell
fails the whole sweep with one line naming its index, the key and the problem, before anything
runs; a combination that only fails when it runs is a row with status ``error``.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..config.errors import format_errors, short_repr
from ..config.loading import apply_overrides, load_raw, read_yaml_text, validate_config
from ..exceptions import ConfigError, ImpedanceLabError, SweepError
from ..resources import config_beside
from .cells import _Base, _ident, _reseed

__all__ = [
    "Cell",
    "SweepSpec",
    "count_cells",
    "deduplicate",
    "estimate_cell_seconds",
    "expand_cells",
    "load_sweep",
]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


class RandomKey(_Strict):
    """Uniform (or log-uniform) samples of one key."""

    low: float = Field(description="lower bound [unit of the key]")
    high: float = Field(description="upper bound [unit of the key]")
    log: bool = Field(False, description="log-uniform (needs 0 < low) [-]")


class RandomSpec(_Strict):
    """N random samples of several keys at once."""

    samples: Annotated[int, Field(ge=0)] = Field(0, description="how many samples [-]")
    seed: int = Field(0, ge=0, description="seed of the sampler [-]")
    keys: dict[str, RandomKey] = Field(default_factory=dict, description="key -> bounds")


class SweepSpec(_Strict):
    """A whole sweep file."""

    description: str = ""
    configs: list[str] = Field(min_length=1, description="base configs: files or shipped names")
    set: list[str] = Field(default_factory=list, description="fixed KEY=VALUE overrides")
    grid: dict[str, list[Any]] = Field(default_factory=dict, description="full factorial")
    zip: dict[str, list[Any]] = Field(default_factory=dict, description="keys varied together")
    random: RandomSpec = Field(default_factory=lambda: RandomSpec.model_validate({}))
    repeats: Annotated[int, Field(ge=1, le=10_000)] = Field(1, description="replicas [-]")
    metrics: list[str] = Field(
        default_factory=list,
        description="metrics computed on request only (metrics.ON_REQUEST_METRICS), e.g. "
        "stability_margin",
    )


@dataclass(frozen=True)
class Cell:
    """One run of a sweep.

    Attributes:
        index: Position in the sweep (0-based).
        config: The base config as the sweep names it.
        values: Swept key -> value (grid, zip and random keys).
        repeat: Replica number (0-based); it offsets the sensor seed.
        raw: The resolved config mapping (base, fixed overrides, swept values).
        key: Hash of the resolved config: the cell's identity on disk.
    """

    index: int
    config: str
    values: dict[str, Any]
    repeat: int
    raw: dict
    key: str


def load_sweep(path: str | Path) -> tuple[SweepSpec, Path]:
    """Read and validate a sweep file (a path, or a shipped study's name).

    Returns:
        The spec and the folder its relative config paths are resolved against.
    """
    from ..resources import resolve_study

    path = resolve_study(path)
    data = read_yaml_text(path.read_bytes(), str(path))
    if not isinstance(data, dict):
        raise SweepError(f"sweep file {path}: top level must be a mapping")
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        key, msg = format_errors(exc, SweepSpec)[0]
        raise SweepError(f"sweep file {path}: {key}: {msg}") from None
    _check_axes(spec, path)
    return spec, path.parent


def _check_axes(spec: SweepSpec, path: Path) -> None:
    from ..metrics import ON_REQUEST_METRICS

    for i, name in enumerate(spec.metrics):
        if name not in ON_REQUEST_METRICS:
            raise SweepError(
                f"sweep file {path}: metrics[{i}]: {name!r} is not a metric computed on "
                f"request; one of {', '.join(ON_REQUEST_METRICS)} (the others are always in "
                "the table)"
            )
    seen: dict[str, str] = {}
    for where, keys in (("grid", spec.grid), ("zip", spec.zip), ("random.keys", spec.random.keys)):
        for key in keys:
            if key in seen:
                raise SweepError(
                    f"sweep file {path}: {key} is swept by both {seen[key]} and {where}"
                )
            seen[key] = where
            if not key or not all(p.strip() for p in key.split(".")):
                raise SweepError(f"sweep file {path}: {where}: {key!r} is not a dotted key")
    for key, values in spec.grid.items():
        if not values:
            raise SweepError(f"sweep file {path}: grid.{key}: needs at least one value")
    lengths = {len(v) for v in spec.zip.values()}
    if len(lengths) > 1:
        detail = ", ".join(f"{k}: {len(v)}" for k, v in spec.zip.items())
        raise SweepError(f"sweep file {path}: zip lists must have equal lengths ({detail})")
    for key, bounds in spec.random.keys.items():
        if not bounds.low <= bounds.high or (bounds.log and not bounds.low > 0):
            raise SweepError(
                f"sweep file {path}: random.keys.{key}: needs low <= high"
                + (" and 0 < low for log" if bounds.log else "")
            )
    if spec.random.keys and spec.random.samples == 0:
        raise SweepError(f"sweep file {path}: random.keys given but random.samples is 0")


def _random_rows(spec: SweepSpec) -> list[dict[str, float]]:
    r = spec.random
    if r.samples == 0:
        return [{}]
    rng = np.random.default_rng(r.seed)
    rows = []
    for _ in range(r.samples):
        row = {}
        for key, b in r.keys.items():
            u = float(rng.uniform())
            row[key] = (
                math.exp(math.log(b.low) + u * (math.log(b.high) - math.log(b.low)))
                if b.log
                else b.low + u * (b.high - b.low)
            )
        rows.append(row)
    return rows


def _hash(raw: dict) -> str:
    text = json.dumps(raw, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:20]


def deduplicate(spec: SweepSpec) -> tuple[SweepSpec, list[str]]:
    """``spec`` without a config, a grid value or a zip row listed twice.

    Returns:
        The spec (the same object when nothing repeats) and one warning line per duplicate.
    """
    warnings: list[str] = []
    configs = list(dict.fromkeys(spec.configs))
    if len(configs) < len(spec.configs):
        twice = sorted({c for c in spec.configs if spec.configs.count(c) > 1})
        warnings.append(f"configs: {', '.join(twice)} listed more than once; run once")
    grid = {}
    for key, values in spec.grid.items():
        idents = [_ident(v) for v in values]
        kept = [v for i, v in enumerate(values) if idents[i] not in idents[:i]]
        if len(kept) < len(values):
            twice = [t for i, t in enumerate(idents) if t in idents[:i]]
            shown = ", ".join(dict.fromkeys(twice))
            warnings.append(f"grid.{key}: {shown} listed more than once; run once")
        grid[key] = kept
    zipped = spec.zip
    if spec.zip:
        n = len(next(iter(spec.zip.values())))
        rows = [_ident([v[i] for v in spec.zip.values()]) for i in range(n)]
        keep = [i for i in range(n) if rows[i] not in rows[:i]]
        if len(keep) < n:
            dropped = sorted(set(range(n)) - set(keep))
            warnings.append(
                f"zip: rows {', '.join(map(str, dropped))} repeat earlier rows; run once"
            )
            zipped = {k: [v[i] for i in keep] for k, v in spec.zip.items()}
    if not warnings:
        return spec, []
    return spec.model_copy(update={"configs": configs, "grid": grid, "zip": zipped}), warnings


def count_cells(spec: SweepSpec) -> int:
    """How many cells ``spec`` expands to, from its lists' lengths (nothing is built)."""
    grid = math.prod(len(v) for v in spec.grid.values())
    zipped = len(next(iter(spec.zip.values()))) if spec.zip else 1
    samples = spec.random.samples or 1
    return len(spec.configs) * grid * zipped * samples * spec.repeats


def estimate_cell_seconds(raw: dict) -> float:
    """Estimated seconds one cell of this raw config takes on one core (for batching and for
    the size check; the compiled engine is about ten times faster than the Python one) [s]."""
    sim = raw.get("simulation") or {}
    task = raw.get("task") or {}
    try:
        steps = float(task.get("duration", 1.0)) / float(sim.get("dt", 1e-3))
        steps *= float(sim.get("substeps", 1))
    except (TypeError, ValueError, ZeroDivisionError):
        steps = 1000.0
    per_step = STEP_SECONDS if sim.get("engine") == "python" else STEP_SECONDS / 10
    return CELL_SECONDS + max(steps, 0.0) * per_step


#: Estimated cost of one control period on the Python engine [s].
STEP_SECONDS = 1.6e-4
#: Estimated fixed cost of a cell (loading, validating and building its experiment) [s].
CELL_SECONDS = 3e-3


def expand_cells(
    spec: SweepSpec,
    base_dir: Path,
    check: bool = True,
    progress: Callable[[int, int], None] | None = None,
    warn: Callable[[str], None] | None = None,
) -> list[Cell]:
    """Every cell of ``spec``, validated before anything runs.

    Each base config is validated (and, when ``check``, built) once, and each swept key's value
    once against it; a cell is then the base's resolved config with those values (a cell whose
    keys change a common part of the config is validated whole). A cell listed twice (the
    same resolved config) is kept once.

    Args:
        progress: Called with (cells done, cells in all) as the cells are expanded.
        warn: Called with a one-line warning when cells are dropped as duplicates.

    Raises:
        SweepError: One line naming the first bad cell's index, its key and the problem.
    """
    rows = list(itertools.product(*_value_rows(spec)))
    total = count_cells(spec)
    cells: list[Cell] = []
    keys: set[str] = set()
    seen = twins = 0
    cwd = base_dir.resolve()
    for config in spec.configs:
        base = _base(spec, config, base_dir, cwd, check)
        for g, z, r in rows:
            values = {**g, **z, **r}
            units = (
                [{k: v} for k, v in g.items()] + ([z] if z else []) + [{k: v} for k, v in r.items()]
            )
            try:
                resolved = base.cell(values, units)
            except ImpedanceLabError as exc:
                shown = ", ".join(f"{k}={short_repr(v, 40)}" for k, v in values.items())
                raise SweepError(
                    f"cell {len(cells)} ({config}{', ' + shown if shown else ''}): {_first(exc)}"
                ) from None
            for repeat in range(spec.repeats):
                seen += 1
                tree = _reseed(resolved, repeat)[0] if repeat else resolved
                key = _hash(tree)
                if key not in keys:
                    keys.add(key)
                    cells.append(Cell(len(cells), config, values, repeat, tree, key))
                else:
                    twins += 1
                if progress is not None:
                    progress(seen, total)
    if twins and warn is not None:
        warn(
            f"sweep: {twins} cell(s) resolve to the same config as an earlier cell (a value "
            "written twice, e.g. 1 and 1.0, or a repeat of a config with no seeded stage); "
            "each distinct config runs once"
        )
    return cells


def _value_rows(spec: SweepSpec) -> tuple[list[dict], list[dict], list[dict]]:
    """The grid's rows (full factorial), the zip's rows and the random samples, each a list of
    ``{dotted key: value}`` (one empty row when the part is not given)."""
    grid_keys = list(spec.grid)
    grid_rows = [
        dict(zip(grid_keys, combo, strict=True)) for combo in itertools.product(*spec.grid.values())
    ]
    zip_len = len(next(iter(spec.zip.values()))) if spec.zip else 1
    zip_rows = (
        [{k: v[i] for k, v in spec.zip.items()} for i in range(zip_len)] if spec.zip else [{}]
    )
    return grid_rows, zip_rows, _random_rows(spec)


def _base(spec: SweepSpec, config: str, base_dir: Path, cwd: Path, check: bool) -> _Base:
    """One base config with ``set`` applied, validated (and built when ``check``), and each
    random key checked at its bounds."""
    path = _config_path(config, base_dir)
    try:
        raw = apply_overrides(load_raw(path), spec.set, cwd=cwd)
        base = _Base(config, raw, path, cwd, check)
    except ImpedanceLabError as exc:
        raise SweepError(f"config {config}: {_first(exc)}") from None
    for key, b in spec.random.keys.items() if spec.random.samples else ():
        try:
            base.bounds(key, b.low, b.high)
        except ImpedanceLabError as exc:
            raise SweepError(
                f"random.keys.{key} ({config}, low={b.low:g}, high={b.high:g}): {_first(exc)}"
            ) from None
    return base


def unseeded(spec: SweepSpec, base_dir: Path) -> list[str]:
    """The base configs of ``spec`` with no seeded stage (their repeats would be identical)."""
    if spec.repeats < 2:
        return []
    out = []
    for config in spec.configs:
        try:
            raw = apply_overrides(
                load_raw(_config_path(config, base_dir)), spec.set, cwd=base_dir.resolve()
            )
            dump = validate_config(raw).model_dump(mode="json")
        except ImpedanceLabError:
            continue
        if _reseed(dump, 1)[1] == 0:
            out.append(config)
    return out


def _first(exc: ImpedanceLabError) -> str:
    if isinstance(exc, ConfigError) and exc.problems:
        key, msg = exc.problems[0]
        return f"{key}: {msg}" if key else msg
    return str(exc)


def _config_path(config: str, base_dir: Path) -> Path:
    """A ``configs`` entry of a sweep (:func:`~impedance_lab.resources.config_beside`)."""
    return config_beside(config, base_dir, "the sweep", lambda m: SweepError(f"configs: {m}"))

"""A sweep file and the cells it expands to.

    configs: [paper/dac_1ms, paper/iac_1ms]     # files (relative to the sweep) or shipped names
    set: ["task.duration=1.5"]                  # optional: fixed overrides of every cell
    grid: {simulation.dt: [0.001, 0.002]}       # full factorial over dotted keys
    zip: {}                                     # keys varying together (equal-length lists)
    random: {samples: 0, seed: 0, keys: {robot.payload.mass: {low: 0, high: 5}}}
    repeats: 1                                  # replicas with distinct sensor seeds

Relative paths in ``set`` and swept values (URDFs, ``./plugin.py:Class`` kinds) are resolved
against the sweep file's folder. A cell is one base config with one value per swept key (``config`` × grid × zip rows × random
samples × repeats, in that order). Every cell is validated and built before anything runs; a
bad one fails the whole sweep with one line naming its index, the key and the problem.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..config.build import build_experiment
from ..config.errors import format_errors, short_repr
from ..config.loading import apply_overrides, load_raw, read_yaml_text, validate_config
from ..exceptions import ConfigError, ImpedanceLabError
from ..resources import resolve_config

__all__ = ["Cell", "SweepError", "SweepSpec", "expand_cells", "load_sweep"]


class SweepError(ImpedanceLabError):
    """A sweep file, or one of its cells, that cannot run."""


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
    seed: int = Field(0, description="seed of the sampler [-]")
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


def expand_cells(spec: SweepSpec, base_dir: Path, check: bool = True) -> list[Cell]:
    """Every cell of ``spec``, validated (and built, when ``check``) before anything runs.

    Raises:
        SweepError: One line naming the first bad cell's index, its key and the problem.
    """
    grid_keys = list(spec.grid)
    grid_rows = [
        dict(zip(grid_keys, combo, strict=True)) for combo in itertools.product(*spec.grid.values())
    ]
    zip_len = len(next(iter(spec.zip.values()))) if spec.zip else 1
    zip_rows = (
        [{k: v[i] for k, v in spec.zip.items()} for i in range(zip_len)] if spec.zip else [{}]
    )
    random_rows = _random_rows(spec)
    cells: list[Cell] = []
    for config in spec.configs:
        path = _config_path(config, base_dir)
        try:
            base = apply_overrides(load_raw(path), spec.set, cwd=base_dir.resolve())
        except ConfigError as exc:
            raise SweepError(f"config {config}: {_first(exc)}") from None
        base_seed = ((base.get("environment") or {}).get("sensor") or {}).get("seed", 0)
        for g, z, r in itertools.product(grid_rows, zip_rows, random_rows):
            values = {**g, **z, **r}
            for repeat in range(spec.repeats):
                index = len(cells)
                items = [f"{k}={json.dumps(v)}" for k, v in values.items()]
                if spec.repeats > 1:
                    items.append(f"environment.sensor.seed={int(base_seed) + repeat}")
                try:
                    raw = apply_overrides(base, items, cwd=base_dir.resolve())
                    cfg = validate_config(raw, str(path))
                    if check:
                        build_experiment(cfg, str(path))
                except ImpedanceLabError as exc:
                    shown = ", ".join(f"{k}={short_repr(v, 40)}" for k, v in values.items())
                    raise SweepError(
                        f"cell {index} ({config}{', ' + shown if shown else ''}): {_first(exc)}"
                    ) from None
                resolved = cfg.model_dump(mode="json")
                cells.append(Cell(index, config, values, repeat, resolved, _hash(resolved)))
    return cells


def _first(exc: ImpedanceLabError) -> str:
    if isinstance(exc, ConfigError) and exc.problems:
        key, msg = exc.problems[0]
        return f"{key}: {msg}" if key else msg
    return str(exc)


def _config_path(config: str, base_dir: Path) -> Path:
    candidate = base_dir / config
    if candidate.is_file():
        return candidate
    try:
        return resolve_config(config)
    except ConfigError:
        raise SweepError(
            f"configs: {config!r} is neither a file beside the sweep nor a shipped config"
        ) from None

"""A validated tune: its Optuna parameters (:class:`Dimension`) and everything a trial's
configs are made from (:class:`TuneSetup`).

A trial's config is the base config, then ``set``, then the trial's parameter values, then the
scenario's overrides (:meth:`TuneSetup.trial_raw`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from ..config import apply_overrides
from .loops import loop_overrides
from .schema import ParamSpec, TuneSpec

__all__ = ["Dimension", "TuneSetup"]


@dataclass(frozen=True)
class Dimension:
    """One Optuna parameter: a gain, or one axis of a per-axis vector gain.

    Attributes:
        name: Optuna's parameter name (the dotted key, ``controller.K1[0]`` per axis).
        key: The dotted config key it sets.
        axis: The vector index it sets (None: the whole key).
        size: Length of the vector the key holds (None: a scalar).
        spec: Its range.
    """

    name: str
    key: str
    axis: int | None
    size: int | None
    spec: ParamSpec


@dataclass(frozen=True)
class TuneSetup:
    """A validated tune file, ready to run.

    Attributes:
        spec: The file's content.
        path: The tune file (None for a spec given in Python).
        config_path: The base config file.
        base: The base config's raw mapping with ``set`` applied.
        dimensions: Optuna's parameters, in order.
        scenario_sets: Each scenario's overrides as ``KEY=VALUE`` strings.
        cwd: Folder relative paths in ``set`` and scenarios are resolved against.
        loop_values: Each gain a ``loops`` transform sets: dotted key -> the base config's
            value (a vector's other axes are kept).
        resolved: The base config validated, as JSON (validated once, at load: the study's
            fingerprint is made from it).
    """

    spec: TuneSpec
    path: Path | None
    config_path: Path
    base: dict
    dimensions: tuple[Dimension, ...]
    scenario_sets: tuple[tuple[str, ...], ...]
    cwd: Path
    loop_values: dict = field(default_factory=dict)
    resolved: dict = field(default_factory=dict)

    @property
    def requested_metrics(self) -> tuple[str, ...]:
        """The metrics computed on request (:data:`~impedance_lab.metrics.ON_REQUEST_METRICS`)
        that an objective or a constraint names: each trial's runs compute them."""
        from ..metrics import ON_REQUEST_METRICS

        spec = self.spec
        named = {m for o in spec.objectives() for m in o.weights()}
        named |= set(spec.constraints.max) | set(spec.constraints.min)
        return tuple(m for m, columns in ON_REQUEST_METRICS.items() if named & set(columns))

    def overrides(self, values: dict[str, float]) -> list[str]:
        """The ``KEY=VALUE`` overrides of one trial's parameter values (by Optuna name)."""
        out: list[str] = []
        by_key: dict[str, list[Dimension]] = {}
        for d in self.dimensions:
            by_key.setdefault(d.key, []).append(d)
        loops = [d for d in self.dimensions if d.key.startswith("loops.")]
        for key, dims in by_key.items():
            if key.startswith("loops."):
                continue
            first = dims[0]
            if first.size is None:
                out.append(f"{key}={json.dumps(_number(values[first.name], first.spec))}")
            elif first.axis is None:
                v = _number(values[first.name], first.spec)
                out.append(f"{key}={json.dumps([v] * first.size)}")
            else:
                vec = [
                    _number(values[d.name], d.spec) for d in sorted(dims, key=lambda d: d.axis or 0)
                ]
                out.append(f"{key}={json.dumps(vec)}")
        if loops:
            out += loop_overrides(self.spec.loops, self.loop_values, values)
        return out

    def trial_raw(self, values: dict[str, float], scenario: int) -> dict:
        """The raw config of one trial in one scenario (not yet validated)."""
        raw = apply_overrides(self.base, self.overrides(values), cwd=self.cwd)
        return apply_overrides(raw, list(self.scenario_sets[scenario]), cwd=self.cwd)


def _number(value: float, spec: ParamSpec) -> float | int:
    return round(value) if spec.integer else float(value)

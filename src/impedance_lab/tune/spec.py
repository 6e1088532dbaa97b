"""A tune file: the config, the gains searched, the scenarios, the objective and the sampler.

    config: paper/dac_1ms                 # a shipped name or a file (relative to the tune file)
    set: [task.duration=1.0]              # optional: fixed overrides of every trial
    trials: 200                           # --trials overrides it
    params:                               # dotted key -> bounds
      controller.K1:     {low: 1000, high: 20000, log: true, axes: tied}
      controller.Lambda: {low: 5, high: 100, log: true}
    scenarios:                            # override sets; every trial is judged on all of them
      - {}
      - {environment.stiffness.scale: 4.0}
    objective: {metric: {max_abs_force_error: 1.0, max_abs_position_error_mm: 1.0}, aggregate: max}
    constraints: {ok: true, max: {contact_losses: 0}}
    sampler: {kind: tpe, seed: 0}

A trial's config is the base config, then ``set``, then the trial's parameter values, then the
scenario's overrides. ``config:`` (and every relative path in ``set`` and the scenarios) is
resolved beside the tune file, never in the working folder. Everything is checked before
anything runs or is written (:func:`load_tune`, :func:`check_options`, :func:`check_scheduler`):
every scenario validates and builds, and so does every parameter at each of its bounds; every
objective and constraint names a number that each scenario's runs produce and that the gains
can change (:func:`metric_problem`), with positive weights and a bound some run can meet
(:data:`LEAST`); the sampler can handle the objectives; the options and the scheduler answer.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..config.build import build_experiment
from ..config.errors import format_errors, short_repr
from ..config.loading import apply_overrides, load_raw, read_yaml_text, validate_config
from ..exceptions import ConfigError, ImpedanceLabError, PluginFailure
from ..metrics import metric_names
from ..resources import config_beside
from ..robot.cache import RobotCache

__all__ = [
    "LEAST",
    "MAX_SEED",
    "MAX_TRIALS",
    "OBJECTIVE_METRICS",
    "Dimension",
    "ObjectiveSpec",
    "ParamSpec",
    "TuneError",
    "TuneSetup",
    "TuneSpec",
    "check_options",
    "check_scheduler",
    "load_tune",
    "metric_problem",
    "prepare",
    "start_values",
]

#: Metrics that are text, not numbers.
_TEXT_METRICS = ("status", "reason", "controller")
#: Wall-clock costs: they differ from one run of the same config to the next.
_TIMING_METRICS = ("controller_us_per_step", "controller_us_mean", "sim_wall_s", "real_time_factor")
#: Booleans of the config (the same in every trial).
_BOOLEAN_METRICS = ("free_space",)
#: Fixed by ``simulation.dt`` and ``task.duration`` in every run that ends ok (a trial is
#: feasible only if all its runs end ok): metric -> the tuned keys that make it vary.
_FIXED_BY = {
    "dt": ("simulation.dt",),
    "steps": ("simulation.dt", "task.duration"),
    "t_end": ("simulation.dt", "task.duration"),
}
#: Metrics an objective or a constraint may name (deterministic numbers of the run), the
#: metrics computed on request last (a trial computes one only when its tune names it).
OBJECTIVE_METRICS = tuple(
    name
    for name in metric_names()
    if name not in (*_TEXT_METRICS, *_TIMING_METRICS, *_BOOLEAN_METRICS)
) + ("stability_margin", "stability_rho")
#: The least value each objective metric takes in any run: a ``constraints.max`` bound below it
#: (for ``dt``, at or below it) can never be met. Sums of squares, magnitudes, counts and times
#: are at least 0 (``peak_force`` is the true normal force, unilateral: f_n ≥ 0, eq. 3); a run
#: logs at least one sample.
LEAST = {name: 0.0 for name in OBJECTIVE_METRICS} | {"steps": 1.0, "stability_margin": -math.inf}
#: The largest value a metric takes in any run, where there is one: a ``constraints.min``
#: bound above it can never be met (1 − ρ ≤ 1: a spectral radius is at least 0).
MOST = {"stability_margin": 1.0}
#: The largest sampler seed (NumPy's seeds, which Optuna's samplers use, are 32-bit).
MAX_SEED = 2**32 - 1
#: The largest trial budget, of a tune file's ``trials`` and of ``--trials``.
MAX_TRIALS = 1_000_000


def metric_problem(name: str) -> str | None:
    """Why ``name`` cannot be an objective or a constraint whatever the config (None: it can)."""
    if name in _TEXT_METRICS:
        return f"{name!r} is text (the run's {name}), not a number"
    if name in _TIMING_METRICS:
        return (
            f"{name!r} is a wall-clock cost: it differs from one run of the same trial to the "
            "next, so a study on it repeats nothing"
        )
    if name in _BOOLEAN_METRICS:
        return f"{name!r} is a boolean of the config (the same in every trial), not a number"
    if name not in OBJECTIVE_METRICS:
        return f"unknown metric {name!r}; one of {', '.join(OBJECTIVE_METRICS)}"
    return None


class TuneError(ImpedanceLabError):
    """A tune file, a tune folder or a tune option that cannot be used."""


class _Strict(BaseModel):
    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, strict=True, populate_by_name=True
    )


class ParamSpec(_Strict):
    """The search range of one gain."""

    low: float = Field(description="lower bound [unit of the key]")
    high: float = Field(description="upper bound [unit of the key]")
    log: bool = Field(False, description="sample log-uniformly (needs 0 < low) [-]")
    integer: bool = Field(False, alias="int", description="integer values only [-]")
    axes: Literal["tied", "per_axis"] | None = Field(
        None,
        description="for a vector gain: one value for every axis (tied), or one each (per_axis)",
    )


class ObjectiveSpec(_Strict):
    """One objective: a metric or a weighted sum of metrics, aggregated over scenarios."""

    metric: str | dict[str, float] = Field(description="a metric, or metric -> weight [-]")
    aggregate: Literal["max", "mean"] = Field("max", description="over the scenarios [-]")

    def weights(self) -> dict[str, float]:
        """Metric -> weight (a single metric has weight 1)."""
        return {self.metric: 1.0} if isinstance(self.metric, str) else dict(self.metric)


class ConstraintsSpec(_Strict):
    """What a feasible trial must satisfy in every scenario."""

    ok: Literal[True] = Field(True, description="every scenario ends ok (always required) [-]")
    max: dict[str, float] = Field(
        default_factory=dict, description="metric -> largest value allowed in any scenario"
    )
    min: dict[str, float] = Field(
        default_factory=dict,
        description="metric -> least value allowed in any scenario (e.g. stability_margin)",
    )


class SamplerSpec(_Strict):
    """Optuna's sampler, seeded."""

    kind: Literal["tpe", "cmaes", "random"] = Field("tpe", description="the sampler [-]")
    seed: int = Field(0, ge=0, le=MAX_SEED, description="its seed, 0 to 2³²−1 [-]")


class RangeSpec(_Strict):
    """A loop's bandwidth or damping range (sampled log-uniformly)."""

    low: float = Field(description="lower bound (> 0) [rad/s for omega, - for zeta]")
    high: float = Field(description="upper bound [rad/s for omega, - for zeta]")


class LoopSpec(_Strict):
    """One loop stated as a bandwidth ω and a damping ratio ζ (:mod:`.bandwidth`)."""

    transform: str = Field(description="the controller's transform (ω, ζ) → gains [-]")
    omega: RangeSpec = Field(description="bandwidth range [rad/s]")
    zeta: RangeSpec | None = Field(None, description="damping-ratio range, if the loop has ζ [-]")


class SearchSpec(_Strict):
    """A study that widens its bounds and runs until its best has converged (:mod:`.search`)."""

    step: Annotated[int, Field(ge=1, le=MAX_TRIALS)] = Field(
        description="trials added per step [-]"
    )
    cap: Annotated[int, Field(ge=1, le=MAX_TRIALS)] = Field(description="the trial cap [-]")
    improvement: float = Field(
        0.02,
        gt=0,
        lt=1,
        description="converged when the best improved by less over its last third [-]",
    )
    near: float = Field(
        0.05, gt=0, lt=0.5, description="a best within this fraction (log) of a bound widens it [-]"
    )
    factor: float = Field(10.0, gt=1, description="a widened bound moves by this factor [-]")
    widen: dict[str, list[float]] = Field(
        default_factory=dict,
        description="parameter -> [lowest, highest] its bounds may widen to (its cap)",
    )


class TuneSpec(_Strict):
    """A whole tune file."""

    description: str = ""
    config: str = Field(description="the base config: a file or a shipped name")
    set: list[str] = Field(default_factory=list, description="fixed KEY=VALUE overrides")
    trials: Annotated[int, Field(ge=1, le=MAX_TRIALS)] = Field(100, description="trial budget [-]")
    params: dict[str, ParamSpec] = Field(default_factory=dict, description="dotted key -> range")
    loops: dict[str, LoopSpec] = Field(
        default_factory=dict, description="loop name -> bandwidth space (:mod:`.bandwidth`)"
    )
    search: SearchSpec | None = Field(None, description="widening and a converged budget")
    scenarios: list[dict[str, Any]] = Field(
        min_length=1, description="override sets (dotted key -> value); the first is nominal"
    )
    objective: ObjectiveSpec | list[ObjectiveSpec] = Field(description="one, or two (Pareto)")
    constraints: ConstraintsSpec = Field(default_factory=lambda: ConstraintsSpec.model_validate({}))
    sampler: SamplerSpec = Field(default_factory=lambda: SamplerSpec.model_validate({}))

    def objectives(self) -> list[ObjectiveSpec]:
        """The objectives as a list (one or two)."""
        return list(self.objective) if isinstance(self.objective, list) else [self.objective]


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
    """

    spec: TuneSpec
    path: Path | None
    config_path: Path
    base: dict
    dimensions: tuple[Dimension, ...]
    scenario_sets: tuple[tuple[str, ...], ...]
    cwd: Path
    loop_values: dict = field(default_factory=dict)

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
            from .bandwidth import loop_overrides

            out += loop_overrides(self, values)
        return out

    def trial_raw(self, values: dict[str, float], scenario: int) -> dict:
        """The raw config of one trial in one scenario (not yet validated)."""
        raw = apply_overrides(self.base, self.overrides(values), cwd=self.cwd)
        return apply_overrides(raw, list(self.scenario_sets[scenario]), cwd=self.cwd)


def _number(value: float, spec: ParamSpec) -> float | int:
    return round(value) if spec.integer else float(value)


def _fail(where: str, key: str, msg: str) -> TuneError:
    return TuneError(f"tune file {where}: {key}: {msg}" if key else f"tune file {where}: {msg}")


def _first(exc: ImpedanceLabError) -> str:
    if isinstance(exc, ConfigError) and exc.problems:
        key, msg = exc.problems[0]
        return f"{key}: {msg}" if key else msg
    return " ".join(str(exc).split())


def load_tune(path: str | Path) -> TuneSetup:
    """Read and validate a tune file (a path, or a shipped tune file's name).

    Raises:
        TuneError: One line naming the dotted key and what was expected.
    """
    from ..resources import resolve_tune

    path = resolve_tune(path)
    where = _label(path)
    data = read_yaml_text(path.read_bytes(), where)
    if not isinstance(data, dict):
        raise TuneError(f"tune file {where}: top level must be a mapping")
    params = data.get("params")
    for key, bounds in params.items() if isinstance(params, dict) else ():
        try:  # each entry alone, so that its own keys are named (params.K1.hi)
            ParamSpec.model_validate(bounds)
        except ValidationError as exc:
            problems = sorted(format_errors(exc, ParamSpec), key=lambda p: "unknown" not in p[1])
            sub, msg = problems[0]
            raise _fail(where, f"params.{key}" + (f".{sub}" if sub else ""), msg) from None
    from .bandwidth import check_loops_raw
    from .search import check_search_raw

    check_loops_raw(data.get("loops"), lambda k, m: _fail(where, k, m))
    check_search_raw(data.get("search"), lambda k, m: _fail(where, k, m))
    objective = data.get("objective")
    entries = (
        [(f"objective[{i}]", o) for i, o in enumerate(objective)]
        if isinstance(objective, list)
        else [("objective", objective)]
    )
    for at, entry in entries if objective is not None else ():
        _check_objective_raw(entry, at, where)
    constraints = data.get("constraints")
    for side, what in (("max", "largest"), ("min", "least")):
        bounds = constraints.get(side) if isinstance(constraints, dict) else None
        for name, bound in bounds.items() if isinstance(bounds, dict) else ():
            if (
                isinstance(bound, bool)
                or not isinstance(bound, (int, float))
                or not math.isfinite(bound)
            ):
                raise _fail(
                    where,
                    f"constraints.{side}.{name}",
                    f"expected a finite number, the {what} value allowed (got "
                    f"{short_repr(bound)})",
                )
    try:
        spec = TuneSpec.model_validate(data)
    except ValidationError as exc:
        key, msg = format_errors(exc, TuneSpec)[0]
        raise _fail(where, key, msg) from None
    return prepare(spec, path.parent, where, path)


def _check_objective_raw(entry: Any, at: str, where: str) -> None:
    """One objective of the file alone, so that its own keys (and each weight) are named."""
    metric = entry.get("metric") if isinstance(entry, dict) else None
    for name, weight in metric.items() if isinstance(metric, dict) else ():
        number = isinstance(weight, (int, float)) and not isinstance(weight, bool)
        if not number or not math.isfinite(weight) or not weight > 0:
            raise _fail(
                where,
                f"{at}.metric.{name}",
                f"weight {short_repr(weight)}: a weight must be a finite positive number "
                "(every objective is minimized: 0 would drop the metric, a negative weight "
                "maximize it)",
            )
    try:
        ObjectiveSpec.model_validate(entry)
    except ValidationError as exc:
        problems = sorted(format_errors(exc, ObjectiveSpec), key=lambda p: "unknown" not in p[1])
        sub, msg = problems[0]
        raise _fail(where, f"{at}.{sub}" if sub else at, msg) from None


def _label(path: Path) -> str:
    """How messages name a tune file: a shipped one by its name (``tuned_comparison/dac``),
    never by the install's path; any other as given."""
    from ..resources import tunes_dir

    try:
        resolved = path.resolve()
        if resolved.suffix == ".yaml" and resolved.parent.parent == tunes_dir().resolve():
            return f"{resolved.parent.name}/{resolved.stem}"
    except OSError:
        pass
    return str(path)


def _lookup(tree: Any, key: str) -> tuple[bool, Any, list[str]]:
    """(found, value, valid keys at the level where the lookup stopped)."""
    node = tree
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return False, None, sorted(node) if isinstance(node, dict) else []
        node = node[part]
    return True, node, []


def prepare(spec: TuneSpec, base_dir: str | Path, where: str = "<tune>", path=None) -> TuneSetup:
    """Check a parsed tune file against its config: keys, bounds, scenarios, metrics.

    Raises:
        TuneError: The first problem, one line with its dotted key.
    """
    base_dir = Path(base_dir).resolve()
    cache = RobotCache()  # one robot model per URDF for all the builds below, not one each
    config_path = config_beside(
        spec.config, base_dir, "the tune file", lambda m: _fail(where, "config", m)
    )
    try:
        base = apply_overrides(load_raw(config_path), spec.set, cwd=base_dir)
        cfg = validate_config(base, str(config_path))
        build_experiment(cfg, str(config_path), robot_cache=cache)
    except PluginFailure:
        raise  # the user's plug-in failed: its own error (exit 4), not the tune file's
    except ImpedanceLabError as exc:
        raise _fail(where, "set" if spec.set else "config", _first(exc)) from None
    resolved = cfg.model_dump(mode="json")

    dims: list[Dimension] = []
    for key, p in spec.params.items():
        at = f"params.{key}"
        if not p.low < p.high:
            raise _fail(where, at, f"needs low < high (got low {p.low:g}, high {p.high:g})")
        if p.log and not p.low > 0:
            raise _fail(where, at, f"log: true needs 0 < low (got low {p.low:g})")
        if p.integer and math.floor(p.high) < math.ceil(p.low):
            raise _fail(where, at, "int: true needs an integer between low and high")
        found, value, valid = _lookup(resolved, key)
        if not found:
            raise _fail(
                where,
                at,
                f"{key} is not a key of config {spec.config}"
                + (f"; valid keys there: {', '.join(valid)}" if valid else ""),
            )
        if isinstance(value, list):
            if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                raise _fail(where, at, f"{key} is not a number or a vector of numbers")
            if p.axes is None:
                raise _fail(
                    where,
                    f"{at}.axes",
                    f"{key} is a vector of {len(value)}: give axes: tied or axes: per_axis",
                )
            if p.axes == "tied":
                dims.append(Dimension(key, key, None, len(value), p))
            else:
                dims += [Dimension(f"{key}[{i}]", key, i, len(value), p) for i in range(len(value))]
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            if p.axes == "per_axis":
                raise _fail(where, f"{at}.axes", f"{key} is a scalar: per_axis needs a vector")
            dims.append(Dimension(key, key, None, None, p))
        else:
            raise _fail(where, at, f"{key} is {short_repr(value)}, not a number to tune")

    from .bandwidth import loop_dimensions
    from .search import check_search

    if not spec.params and not spec.loops:
        raise _fail(where, "params", "give at least one gain to tune (params or loops)")
    loop_dims, loop_values = loop_dimensions(
        spec, resolved, {d.key for d in dims}, lambda k, m: _fail(where, k, m)
    )
    dims += loop_dims
    check_search(spec, dims, lambda k, m: _fail(where, k, m))

    scenario_sets: list[tuple[str, ...]] = []
    for i, scenario in enumerate(spec.scenarios):
        items = []
        for key, value in scenario.items():
            if not isinstance(key, str) or not key or not all(p.strip() for p in key.split(".")):
                raise _fail(where, f"scenarios[{i}]", f"{short_repr(key)} is not a dotted key")
            if key in spec.params or key in loop_values:
                raise _fail(
                    where, f"scenarios[{i}].{key}", "is a tuned param; a scenario may not set it"
                )
            items.append(f"{key}={json.dumps(value)}")
        scenario_sets.append(tuple(items))

    _check_objectives(spec, where)
    _check_sampler(spec, dims, where)

    setup_ = TuneSetup(
        spec, path, config_path, base, tuple(dims), tuple(scenario_sets), base_dir, loop_values
    )
    nominal = start_values(setup_, resolved)
    scenario_cfgs = [
        _check(setup_, nominal, i, f"scenarios[{i}]", where, cache=cache)
        for i in range(len(scenario_sets))
    ]
    for d in dims:
        for bound in ("low", "high"):
            values = dict(nominal)
            values[d.name] = getattr(d.spec, bound)
            _check(setup_, values, 0, f"params.{d.key}", where, f" at its {bound} bound", cache)
    _check_metrics(spec, scenario_cfgs, where)
    return setup_


def _objective_at(spec: TuneSpec, o: int) -> str:
    return "objective" if not isinstance(spec.objective, list) else f"objective[{o}]"


def _check_objectives(spec: TuneSpec, where: str) -> None:
    """Names, weights and count of the objectives, and the constraints' names and bounds, as
    far as they can be judged without the config."""
    if isinstance(spec.objective, list) and not 1 <= len(spec.objective) <= 2:
        raise _fail(
            where, "objective", f"one objective or a list of two (got {len(spec.objective)})"
        )
    for o, obj in enumerate(spec.objectives()):
        at = f"{_objective_at(spec, o)}.metric"
        weights = obj.weights()
        if not weights:
            raise _fail(where, at, "needs at least one metric")
        for name, weight in weights.items():
            key = at if isinstance(obj.metric, str) else f"{at}.{name}"
            problem = metric_problem(name)
            if problem:
                raise _fail(where, key, problem)
            if not (math.isfinite(weight) and weight > 0):  # a TuneSpec made in Python
                raise _fail(
                    where,
                    key,
                    f"weight {weight:g}: a weight must be a finite positive number (every "
                    "objective is minimized: 0 would drop the metric, a negative weight "
                    "maximize it)",
                )
    for name, bound in spec.constraints.max.items():
        at = f"constraints.max.{name}"
        problem = metric_problem(name)
        if problem:
            raise _fail(where, at, problem)
        least = LEAST[name]
        if bound < least or (name == "dt" and bound <= least):
            op = "above" if name == "dt" else "at least"
            raise _fail(
                where,
                at,
                f"no run can meet {name} <= {bound:g}: it is {op} {least:g} in every run",
            )
    for name, bound in spec.constraints.min.items():
        at = f"constraints.min.{name}"
        problem = metric_problem(name)
        if problem:
            raise _fail(where, at, problem)
        most = MOST.get(name, math.inf)
        if bound > most:
            raise _fail(
                where, at, f"no run can meet {name} >= {bound:g}: it is at most {most:g}"
            )


def _check_sampler(spec: TuneSpec, dims: list[Dimension], where: str) -> None:
    if spec.sampler.kind != "cmaes":
        return
    if len(spec.objectives()) > 1:
        raise _fail(
            where,
            "sampler.kind",
            "cmaes optimizes one objective; a list of two objectives (a Pareto study) needs "
            "tpe or random",
        )
    if len(dims) < 2:
        raise _fail(
            where,
            "sampler.kind",
            "cmaes needs at least two tuned parameters (Optuna samples a single one at "
            "random instead); use tpe or random, or tune more",
        )


def _produced(cfg) -> tuple[bool, tuple[str, ...]]:
    """(the config is in free space, its task axes): what decides which metrics a run has."""
    env = cfg.environment
    return env.wall is None and env.surface is None, tuple(cfg.robot.task_axes)


def _check_metrics(spec: TuneSpec, scenario_cfgs: list, where: str) -> None:
    """Every metric an objective or a constraint names is produced by every scenario's runs,
    and can change with the tuned parameters."""
    from ..metrics import DEFLECTION_METRICS, FORCE_METRICS

    named: list[tuple[str, str]] = []
    for o, obj in enumerate(spec.objectives()):
        at = f"{_objective_at(spec, o)}.metric"
        named += [(at if isinstance(obj.metric, str) else f"{at}.{m}", m) for m in obj.weights()]
    named += [(f"constraints.max.{m}", m) for m in spec.constraints.max]
    named += [(f"constraints.min.{m}", m) for m in spec.constraints.min]
    tuned = set(spec.params)
    produced = [_produced(cfg) for cfg in scenario_cfgs]
    for at, name in named:
        for i, (free, axes) in enumerate(produced):
            if free and name in FORCE_METRICS:
                raise _fail(
                    where,
                    at,
                    f"{name} is not a metric of scenarios[{i}]: it is in free space (no "
                    "environment.wall or environment.surface), which has no force metrics",
                )
            if name in DEFLECTION_METRICS and name.rsplit("_", 1)[1] not in axes:
                raise _fail(
                    where,
                    at,
                    f"{name} is not a metric of scenarios[{i}]: its task axes are "
                    f"{', '.join(axes)} (robot.task_axes), so it has deflection_max_ and "
                    f"deflection_rms_ of {', '.join(axes)} only",
                )
        varying = _FIXED_BY.get(name)
        if varying is not None and not tuned & set(varying):
            raise _fail(
                where,
                at,
                f"{name} is the same in every trial (fixed by simulation.dt and task.duration "
                f"in every run that ends ok): tune {' or '.join(varying)} to make it vary",
            )
        if name == "sse_orientation" and not any(
            a in ("rx", "ry", "rz") for _, axes in produced for a in axes
        ):
            raise _fail(
                where,
                at,
                "sse_orientation is 0 in every run: no scenario's task has a rotational axis "
                f"(robot.task_axes: {', '.join(produced[0][1])})",
            )


def start_values(setup_: TuneSetup, resolved: dict) -> dict[str, float]:
    """The config's own value of every dimension (a loop's: the inverse of its transform)."""
    from .bandwidth import loop_start

    out = {d.name: _start(d, resolved) for d in setup_.dimensions if not d.key.startswith("loops.")}
    return out | loop_start(setup_)


def _start(d: Dimension, resolved: dict) -> float:
    """The config's own value of a dimension (for the scenario checks)."""
    _, value, _ = _lookup(resolved, d.key)
    if isinstance(value, list):
        value = value[d.axis if d.axis is not None else 0]
    return float(value)


def _check(
    setup_: TuneSetup,
    values: dict,
    scenario: int,
    at: str,
    where: str,
    what: str = "",
    cache: RobotCache | None = None,
):
    """The validated config of one trial's scenario, which builds (else one line at ``at``)."""
    try:
        raw = setup_.trial_raw(values, scenario)
        cfg = validate_config(raw, str(setup_.config_path))
        build_experiment(cfg, str(setup_.config_path), robot_cache=cache)
    except PluginFailure:
        raise
    except ImpedanceLabError as exc:
        raise _fail(where, at, f"the config refuses it{what}: {_first(exc)}") from None
    return cfg


def check_options(
    trials: int | None = None, workers: int | None = None, seed: int | None = None
) -> None:
    """``--trials`` (1 to :data:`MAX_TRIALS`), ``--workers`` (at least 1) and ``--seed``
    (0 to :data:`MAX_SEED`), before anything is read or written.

    Raises:
        TuneError: One line naming the option.
    """
    for option, value in (("--trials", trials), ("--workers", workers), ("--seed", seed)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
            raise TuneError(f"{option}: must be an integer (got {short_repr(value)})")
    if trials is not None and trials < 1:
        raise TuneError(f"--trials: must be at least 1 (got {trials})")
    if trials is not None and trials > MAX_TRIALS:
        raise TuneError(
            f"--trials: at most {MAX_TRIALS} (got {trials}), the cap of a tune file's trials"
        )
    if workers is not None and workers < 1:
        raise TuneError(f"--workers: must be at least 1 (got {workers})")
    if seed is not None and not 0 <= seed <= MAX_SEED:
        raise TuneError(
            f"--seed: must be in 0..{MAX_SEED} (a 32-bit seed, as Optuna's samplers take; "
            f"got {seed})"
        )


def check_scheduler(scheduler: str | None, timeout: float | None = None) -> None:
    """The scheduler in force (``scheduler``, else ``DASK_SCHEDULER_ADDRESS``; none: a local
    cluster) is a well-formed address that answers as a Dask scheduler within ``timeout`` [s]
    (default the sweep's 20 s), before anything is written.

    Raises:
        SchedulerError: One line naming ``--scheduler`` or ``DASK_SCHEDULER_ADDRESS``.
    """
    from ..sweep.engine import CONNECT_TIMEOUT, _probe, _scheduler_address, check_address

    given = _scheduler_address(scheduler)
    if given is None:
        return
    address, source = given
    scheme, host, port = check_address(address, source)
    if scheme == "tcp":
        _probe(address, source, host, port, CONNECT_TIMEOUT if timeout is None else timeout)

"""Which metrics a tune's objectives and constraints may name, and the checks of those names.

An objective or a constraint names a number that every scenario's runs produce and that the
gains can change (:func:`metric_problem`, :func:`check_metrics`), with positive weights and a
bound some run can meet (:data:`LEAST`); the sampler can handle the objectives
(:func:`check_sampler`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..metrics import metric_names
from .errors import fail
from .schema import TuneSpec

if TYPE_CHECKING:
    from .setup import Dimension

__all__ = [
    "LEAST",
    "OBJECTIVE_METRICS",
    "check_metrics",
    "check_objectives",
    "check_sampler",
    "metric_problem",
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


def _objective_at(spec: TuneSpec, o: int) -> str:
    return "objective" if not isinstance(spec.objective, list) else f"objective[{o}]"


def check_objectives(spec: TuneSpec, where: str) -> None:
    """Names, weights and count of the objectives, and the constraints' names and bounds, as
    far as they can be judged without the config."""
    if isinstance(spec.objective, list) and not 1 <= len(spec.objective) <= 2:
        raise fail(
            where, "objective", f"one objective or a list of two (got {len(spec.objective)})"
        )
    for o, obj in enumerate(spec.objectives()):
        at = f"{_objective_at(spec, o)}.metric"
        weights = obj.weights()
        if not weights:
            raise fail(where, at, "needs at least one metric")
        for name, weight in weights.items():
            key = at if isinstance(obj.metric, str) else f"{at}.{name}"
            problem = metric_problem(name)
            if problem:
                raise fail(where, key, problem)
            if not (math.isfinite(weight) and weight > 0):  # a TuneSpec made in Python
                raise fail(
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
            raise fail(where, at, problem)
        least = LEAST[name]
        if bound < least or (name == "dt" and bound <= least):
            op = "above" if name == "dt" else "at least"
            raise fail(
                where,
                at,
                f"no run can meet {name} <= {bound:g}: it is {op} {least:g} in every run",
            )
    _check_min_constraints(spec, where)


def _check_min_constraints(spec: TuneSpec, where: str) -> None:
    """Each ``constraints.min`` bound names a metric and is not above its largest value."""
    for name, bound in spec.constraints.min.items():
        at = f"constraints.min.{name}"
        problem = metric_problem(name)
        if problem:
            raise fail(where, at, problem)
        most = MOST.get(name, math.inf)
        if bound > most:
            raise fail(where, at, f"no run can meet {name} >= {bound:g}: it is at most {most:g}")


def check_sampler(spec: TuneSpec, dims: Sequence[Dimension], where: str) -> None:
    if spec.sampler.kind != "cmaes":
        return
    if len(spec.objectives()) > 1:
        raise fail(
            where,
            "sampler.kind",
            "cmaes optimizes one objective; a list of two objectives (a Pareto study) needs "
            "tpe or random",
        )
    if len(dims) < 2:
        raise fail(
            where,
            "sampler.kind",
            "cmaes needs at least two tuned parameters (Optuna samples a single one at "
            "random instead); use tpe or random, or tune more",
        )


def _produced(cfg) -> tuple[bool, tuple[str, ...]]:
    """(the config is in free space, its task axes): what decides which metrics a run has."""
    env = cfg.environment
    return env.wall is None and env.surface is None, tuple(cfg.robot.task_axes)


def check_metrics(spec: TuneSpec, scenario_cfgs: list, where: str) -> None:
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
                raise fail(
                    where,
                    at,
                    f"{name} is not a metric of scenarios[{i}]: it is in free space (no "
                    "environment.wall or environment.surface), which has no force metrics",
                )
            if name in DEFLECTION_METRICS and name.rsplit("_", 1)[1] not in axes:
                raise fail(
                    where,
                    at,
                    f"{name} is not a metric of scenarios[{i}]: its task axes are "
                    f"{', '.join(axes)} (robot.task_axes), so it has deflection_max_ and "
                    f"deflection_rms_ of {', '.join(axes)} only",
                )
        varying = _FIXED_BY.get(name)
        if varying is not None and not tuned & set(varying):
            raise fail(
                where,
                at,
                f"{name} is the same in every trial (fixed by simulation.dt and task.duration "
                f"in every run that ends ok): tune {' or '.join(varying)} to make it vary",
            )
        if name == "sse_orientation" and not any(
            a in ("rx", "ry", "rz") for _, axes in produced for a in axes
        ):
            raise fail(
                where,
                at,
                "sse_orientation is 0 in every run: no scenario's task has a rotational axis "
                f"(robot.task_axes: {', '.join(produced[0][1])})",
            )

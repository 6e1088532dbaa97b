"""The tune file's schema: pydantic models, strict (unknown keys and wrong types refused).

:func:`~.loading.load_tune` reads a file into a :class:`TuneSpec` (each entry checked alone
first, so that its own key is named); :func:`~.validate.prepare` checks it against its config.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "MAX_SEED",
    "MAX_TRIALS",
    "ConstraintsSpec",
    "LoopSpec",
    "ObjectiveSpec",
    "ParamSpec",
    "RangeSpec",
    "SamplerSpec",
    "SearchSpec",
    "TuneSpec",
]

#: The largest sampler seed (NumPy's seeds, which Optuna's samplers use, are 32-bit).
MAX_SEED = 2**32 - 1
#: The largest trial budget, of a tune file's ``trials`` and of ``--trials``.
MAX_TRIALS = 1_000_000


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

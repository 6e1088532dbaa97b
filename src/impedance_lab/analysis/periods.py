"""The largest stable T_s (:func:`largest_stable_period`): evaluate listed periods, then
bisect between the last stable and the first unstable one on the growth rate."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .results import NEUTRAL_RATE, Mode, StabilityError, StabilityReport, _finite

__all__ = [
    "PeriodVerdict",
    "StablePeriod",
    "check_periods",
    "largest_stable_period",
    "verdict_of",
]


@dataclass(frozen=True)
class PeriodVerdict:
    """One evaluated T_s.

    Attributes:
        period: T_s [s].
        stable: Every growth window's rate is below ν = :data:`NEUTRAL_RATE` (and the run
            reached every time).
        growth_rate: The largest windowed growth rate [1/s] (+inf: the run diverged first).
        max_rho: The largest frozen ρ [-] (NaN when the run diverged first).
        worst_time: The time of the largest ρ, or of the divergence [s].
        mode: The dominant mode at that time (None when the run diverged first).
        bisection: Evaluated while bisecting (not one of the listed periods).
    """

    period: float
    stable: bool
    growth_rate: float
    max_rho: float
    worst_time: float
    mode: Mode | None
    bisection: bool = False

    def as_dict(self) -> dict:
        """Plain JSON (NaN and inf as None)."""
        return {
            "period": self.period,
            "stable": self.stable,
            "growth_rate": _finite(self.growth_rate),
            "max_rho": _finite(self.max_rho),
            "worst_time": self.worst_time,
            "mode": self.mode.as_dict() if self.mode is not None else None,
            "bisection": self.bisection,
        }


@dataclass(frozen=True)
class StablePeriod:
    """The predicted largest stable T_s.

    Attributes:
        period: The largest T_s found stable [s] (None: none of the listed ones is).
        first_unstable: The smallest T_s found unstable above it [s] (None: all stable).
        crossing_mode: The dominant mode at the first unstable T_s's worst time.
        crossing_time: That time of the task [s].
        verdicts: Every evaluated T_s, in increasing order.
    """

    period: float | None
    first_unstable: float | None
    crossing_mode: Mode | None
    crossing_time: float | None
    verdicts: tuple[PeriodVerdict, ...]

    def as_dict(self) -> dict:
        """stability.json's ``periods`` part."""
        return {
            "largest_stable_period": self.period,
            "first_unstable_period": self.first_unstable,
            "crossing_mode": self.crossing_mode.as_dict() if self.crossing_mode else None,
            "crossing_time": self.crossing_time,
            "verdicts": [v.as_dict() for v in self.verdicts],
        }


def check_periods(periods: Sequence[float]) -> list[float]:
    """The listed T_s [s], sorted, if the list is non-empty and every one positive and finite."""
    if not periods:
        raise StabilityError("--periods: give at least one sample period [s], e.g. 0.001,0.002")
    for p in periods:
        if not (math.isfinite(p) and p > 0.0):
            raise StabilityError(
                f"--periods: each period must be a positive number of s, got {p:g}"
            )
    return sorted(set(float(p) for p in periods))


def largest_stable_period(
    evaluate: Callable[[float], PeriodVerdict],
    periods: Sequence[float],
    bisections: int = 4,
    snap: Callable[[float], float] | None = None,
) -> StablePeriod:
    """Evaluate each of ``periods`` [s] (:func:`check_periods`), then bisect between the last
    stable and the first unstable one above it on the growth rate (``bisections`` halvings,
    each midpoint through ``snap`` when given, e.g. to a period the run's duration allows).

    Args:
        evaluate: T_s -> its :class:`PeriodVerdict` (one run and its Jacobians).
    """
    listed = check_periods(periods)
    verdicts = {p: evaluate(p) for p in listed}
    stable = [p for p in listed if verdicts[p].stable]
    lo = max(stable) if stable else None
    above = [p for p in listed if not verdicts[p].stable and (lo is None or p > lo)]
    hi = min(above) if above else None
    if lo is not None and hi is not None:
        for _ in range(bisections):
            mid = 0.5 * (lo + hi)
            if snap is not None:
                mid = snap(mid)
            if not (lo < mid < hi) or mid in verdicts:
                break
            v = evaluate(mid)
            verdicts[mid] = PeriodVerdict(
                v.period, v.stable, v.growth_rate, v.max_rho, v.worst_time, v.mode, True
            )
            if v.stable:
                lo = mid
            else:
                hi = mid
    crossing = verdicts[hi] if hi is not None else None
    return StablePeriod(
        lo,
        hi,
        crossing.mode if crossing is not None else None,
        crossing.worst_time if crossing is not None else None,
        tuple(verdicts[p] for p in sorted(verdicts)),
    )


def verdict_of(report: StabilityReport, period: float) -> PeriodVerdict:
    """A :class:`PeriodVerdict` from one period's analysis: stable when the run reached every
    analysed time and every growth window's rate is below 0 (without windows, max ρ < 1); a
    run that stopped first is unstable, its worst time the first time it did not reach."""
    worst = report.worst
    if report.unreached:
        return PeriodVerdict(
            period, False, math.inf, report.max_rho, report.unreached[0], worst.dominant
        )
    rate = report.max_growth_rate
    stable = rate < NEUTRAL_RATE if not math.isnan(rate) else report.max_rho < 1.0
    if report.windows:
        w = max(report.windows, key=lambda w: w.rate)
        at = min(report.points, key=lambda p: abs(p.time - w.start))
    else:
        at = worst
    return PeriodVerdict(period, bool(stable), rate, report.max_rho, at.time, at.dominant)

"""The stability analysis of a config: build its experiment, take its one-period map
(:func:`impedance_lab.simulation.period_map`) and analyse it (:mod:`.stability`).

Example:
    >>> from impedance_lab.analysis.runs import analyse_config
    >>> report = analyse_config("paper/dac_4ms", times=[0.5, 1.0, 1.5])
    >>> report.margin, report.worst.dominant.frequency_hz
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .stability import (
    PeriodVerdict,
    StabilityError,
    StabilityReport,
    StablePeriod,
    analyse,
    check_periods,
    check_times,
    every,
    largest_stable_period,
    verdict_of,
)

__all__ = [
    "DEFAULT_TIMES",
    "DEFAULT_WINDOW",
    "analyse_config",
    "analyse_experiment",
    "build",
    "default_times",
    "margin_of",
    "predict_period",
]

#: Analysed times when none are asked for: this many, evenly spread over the run.
DEFAULT_TIMES = 10
#: Periods in a growth window (the CLI's ``--window``).
DEFAULT_WINDOW = 10


def build(config: str | Path, overrides: Sequence[str] = ()) -> tuple[Any, Any, Path]:
    """(validated config, experiment, config path) of ``config`` with ``overrides``."""
    from ..config import build_experiment, load_config
    from ..resources import check_runnable, resolve_config
    from ..robot.cache import process_robot_cache

    path = resolve_config(config)
    check_runnable(path)
    cfg = load_config(path, list(overrides))
    exp = build_experiment(cfg, str(path), robot_cache=process_robot_cache())
    return cfg, exp, path


def _period_map(exp: Any, engine: str | None):
    """The experiment's one-period map on ``engine``, refusing one the analysis cannot
    linearize. Without ``engine``, the config's: ``compiled`` when every part has a compiled
    state, else Python (as a run falls back); ``compiled`` asked for explicitly and not
    available is one line."""
    from ..exceptions import NotCompilable
    from ..simulation import period_map

    if engine is None:
        engine = _engine_of(exp)
        try:
            pmap = period_map(exp, engine=engine)
        except (NotCompilable, ImportError):
            pmap = period_map(exp, engine="python")
    else:
        try:
            pmap = period_map(exp, engine=engine)
        except ImportError:
            raise StabilityError(
                "--engine compiled: this build's compiled engine has no one-period map; use "
                "--engine python"
            ) from None
    check_stateful(exp, pmap)
    return pmap


def _engine_of(exp: Any) -> str:
    return "python" if getattr(exp, "engine", "compiled") == "python" else "compiled"


def check_stateful(exp: Any, pmap: Any = None) -> None:
    """Refuse a user's controller that declares no state (``state_fields``; the period map
    lists it in ``stateless``): whatever memory it keeps, a period cannot be stepped from a
    given state, so its loop cannot be linearized."""
    ctrl = exp.controller
    missing = [m for m in ("state_names", "state", "set_state") if not hasattr(ctrl, m)]
    stateless = [s for s in getattr(pmap, "stateless", ()) if s.startswith("controller")]
    if missing or stateless:
        raise StabilityError(
            f"controller.kind: {type(ctrl).__name__} declares no state: the stability "
            "analysis steps the loop from a given state and needs a controller whose memory "
            "is its state (state_fields; see docs/stability.md)"
        )


def default_times(duration: float, dt: float, count: int = DEFAULT_TIMES) -> list[float]:
    """``count`` times spread evenly over the run, the first at T/count, the last one window
    before the end: t_j = j·T/count, j = 1 … count, pulled in to T − (W + 1)·T_s [s]."""
    last = duration - (DEFAULT_WINDOW + 1) * dt
    return [min(j * duration / count, last) for j in range(1, count + 1)]


def resolve_times(
    at: Sequence[float] | None, spacing: float | None, duration: float, dt: float
) -> list[float]:
    """The analysed times of ``--at`` / ``--every`` (default :func:`default_times`), each
    checked to lie in the run."""
    if at is not None:
        if not at:
            raise StabilityError("--at: give at least one time [s], e.g. --at 0.5,1.0")
        return check_times(at, duration)
    if spacing is not None:
        return every(spacing, duration, dt)
    return default_times(duration, dt)


def analyse_experiment(
    exp: Any,
    times: Sequence[float] | None = None,
    window: int = DEFAULT_WINDOW,
    engine: str | None = None,
) -> StabilityReport:
    """:func:`~.stability.analyse` of an experiment's one-period map at ``times`` [s]
    (default :func:`default_times`); the growth windows are cut at the end of the run.

    A run that stops (diverges) before the default times is analysed at up to
    :data:`DEFAULT_TIMES` periods spread over the periods it reached instead (one more run,
    for its stop time): the linearization of the periods before a divergence says which
    mode left the unit circle.
    """
    pmap = _period_map(exp, engine)
    defaulted = times is None
    times = (
        default_times(exp.duration, exp.dt) if times is None else check_times(times, exp.duration)
    )
    try:
        report = _analyse(pmap, exp, times, window)
    except StabilityError as exc:
        if not (defaulted and "stopped before" in str(exc)):
            raise
        report = None
    if defaulted and (report is None or report.unreached):
        result = exp.run()
        k_stop = round(float(result.t[-1]) / exp.dt) if result.steps else 0
        if k_stop < 2:
            raise StabilityError(
                f"stability: the run stops at t = {k_stop * exp.dt:g} s, before a period "
                "that can be linearized (t > 0)"
            ) from None
        count = min(DEFAULT_TIMES, k_stop - 1)
        ks = sorted({max(1, round(j * (k_stop - 1) / count)) for j in range(1, count + 1)})
        report = _analyse(pmap, exp, [k * exp.dt for k in ks], window)
    assert report is not None
    return report


def _analyse(pmap: Any, exp: Any, times: Sequence[float], window: int) -> StabilityReport:
    last_start = exp.duration - exp.dt
    w = max(0, min(window, math.floor((last_start - max(times)) / exp.dt + 1e-9) + 1))
    return analyse(pmap, times, window=w if window else 0)


def analyse_config(
    config: str | Path,
    overrides: Sequence[str] = (),
    times: Sequence[float] | None = None,
    window: int = DEFAULT_WINDOW,
    engine: str | None = None,
) -> StabilityReport:
    """Build ``config`` and analyse its loop at ``times`` [s] (default :func:`default_times`)."""
    _, exp, _ = build(config, overrides)
    return analyse_experiment(exp, times, window, engine)


def period_verdict(
    config: str | Path,
    overrides: Sequence[str],
    period: float,
    times: Sequence[float] | None,
    window: int = DEFAULT_WINDOW,
    engine: str | None = None,
) -> PeriodVerdict:
    """Whether T_s = ``period`` [s] is stable for ``config``: its growth windows at ``times``
    (default :func:`default_times` of that period). A run that stops before the last
    analysed time is unstable (growth rate +inf, the first time it missed as the worst)."""
    _, exp, _ = build(config, [*overrides, f"simulation.dt={period!r}"])
    ts = list(times) if times is not None else default_times(exp.duration, exp.dt)
    try:
        report = analyse_experiment(exp, ts, window, engine)
    except StabilityError as exc:
        if "stopped before" not in str(exc):
            raise
        # diverged before the first time: the periods it reached say which mode grew
        report = analyse_experiment(exp, None, window, engine)
        v = verdict_of(report, period)
        return PeriodVerdict(period, False, math.inf, report.max_rho, min(ts), v.mode)
    return verdict_of(report, period)


def predict_period(
    config: str | Path,
    overrides: Sequence[str],
    periods: Sequence[float],
    times: Sequence[float] | None = None,
    window: int = DEFAULT_WINDOW,
    engine: str | None = None,
    bisections: int = 4,
) -> StablePeriod:
    """The largest stable T_s of ``config``: each of ``periods`` [s], then bisection
    between the last stable and the first unstable on the growth rate
    (:func:`~.stability.largest_stable_period`; each midpoint moved to the nearest
    T / N, N whole, that the run's duration T allows)."""
    listed = check_periods(periods)
    _, exp, _ = build(config, overrides)
    duration = exp.duration

    def snap(period: float) -> float:
        return duration / max(1, round(duration / period))

    return largest_stable_period(
        lambda p: period_verdict(config, overrides, p, times, window, engine),
        listed,
        bisections=bisections,
        snap=snap,
    )


def margin_of(exp: Any, engine: str | None = None) -> tuple[float, float]:
    """The ``stability_margin`` metric of an experiment: 1 − max ρ over
    :func:`default_times` (frozen Jacobians only, no windows), and the time of that max ρ [s]."""
    report = analyse_experiment(exp, None, window=0, engine=engine)
    return report.margin, report.worst.time

"""A study that searches until it is done: bounds widened away from the best, and a budget run
in steps until the best has converged.

A tune file's ``search`` block::

    search:
      step: 20               # trials added per step
      cap: 200               # the trial cap (--trials overrides it)
      improvement: 0.02      # converged: the best improved by less than 2 % over its last third
      near: 0.05             # a best within 5 % (log) of a bound widens that bound
      factor: 10             # ... by ×10
      widen:                 # parameter -> [lowest, highest] its bounds may reach (the cap)
        loops.position.omega: [1.0, 1.0e5]

:func:`run_search` runs the study (:func:`~impedance_lab.tune.engine.run_tune`, the same
``study.db``) to ``step`` trials, then after every step:

* **Widening.** For each parameter named in ``widen``: when the best trial's value is within
  ``near`` of a bound (the fraction of the range, on a log scale for a log parameter,
  :func:`near_bound`), that bound moves ×``factor`` outward (÷ for a low bound, for a linear
  parameter the range's width), clipped at its cap. A bound already at its cap is not moved;
  the summary names it (``stopped_by``). The widened ranges hold for every later trial:
  Optuna stores each trial's range in ``study.db`` (its distribution), ``trials.parquet`` has
  it as ``<param>.low`` / ``<param>.high``, and the widenings are a study user attribute
  (``impedance_lab_search``) and in ``search.yaml``.
* **Convergence.** The study is converged when at least two steps have run, no bound moved in
  the last one, and the best value improved by less than ``improvement`` (relative) over the
  last third of the trials (:func:`converged`). Otherwise another ``step`` trials run, up to
  ``cap``.

``search.yaml`` (written atomically) is the summary: trials, converged or not, each step's
best, every widening, the bounds that stopped at their caps and the final ranges.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from pathlib import Path
from typing import Any

import yaml

from ..outputs import write_text_atomic
from .search_block import check_search, check_search_raw
from .setup import TuneSetup

__all__ = [
    "BOUNDS_KEY",
    "SEARCH_KEY",
    "check_search",
    "check_search_raw",
    "converged",
    "near_bound",
    "run_search",
    "widen_step",
    "widened",
]

#: Study user attribute: the current ranges (parameter -> [low, high]).
BOUNDS_KEY = "impedance_lab_bounds"
#: Study user attribute: the search's record (steps, widenings, caps reached).
SEARCH_KEY = "impedance_lab_search"


def near_bound(value: float, low: float, high: float, log: bool, near: float) -> str | None:
    """``"low"`` or ``"high"`` when ``value`` is within ``near`` of that bound, as a fraction of
    the range (of log(high/low) for a log parameter), else None."""
    if log:
        span = math.log(high / low)
        a, b = math.log(value / low), math.log(high / value)
    else:
        span = high - low
        a, b = value - low, high - value
    if a <= near * span:
        return "low"
    if b <= near * span:
        return "high"
    return None


def widened(low: float, high: float, side: str, log: bool, factor: float, cap: tuple[float, float]):
    """The range with ``side`` moved ×``factor`` outward (clipped at ``cap``); None when that
    bound is already at its cap."""
    lo_cap, hi_cap = cap
    if side == "low":
        new = low / factor if log else low - (factor - 1) * (high - low)
        new = max(new, lo_cap)
        return None if new >= low else (new, high)
    new = high * factor if log else high + (factor - 1) * (high - low)
    new = min(new, hi_cap)
    return None if new <= high else (low, new)


def widen_step(
    s,
    logs: dict[str, bool],
    bounds: dict,
    best: dict,
    trials: int,
    record: dict,
    say=lambda m: None,
) -> list[str]:
    """One step's widening, in place: every parameter of ``s.widen`` whose ``best`` value is
    near a bound of ``bounds`` has that bound moved (recorded in ``record["widenings"]``), or,
    when it is already at its cap, named in ``record["stopped_by"]``. Returns the bounds moved
    (``<param>.low`` / ``<param>.high``)."""
    moved = []
    for name, (lo_cap, hi_cap) in s.widen.items():
        low, high = bounds[name]
        side = near_bound(best[name], low, high, logs[name], s.near)
        if side is None:
            continue
        new = widened(low, high, side, logs[name], s.factor, (lo_cap, hi_cap))
        bound = f"{name}.{side}"
        if new is None:
            if bound not in record["stopped_by"]:
                record["stopped_by"].append(bound)
                say(f"tune: search: {bound} is at its cap {low if side == 'low' else high:g}; "
                    "the best sits there")  # fmt: skip
            continue
        record["widenings"].append({"after_trial": trials, "param": name, "bound": side,
                                    "old": [low, high], "new": list(new)})  # fmt: skip
        bounds[name] = list(new)
        moved.append(bound)
        say(f"tune: search: best at {name}'s {side} bound; widened to [{new[0]:g}, {new[1]:g}]")
    return moved


def best_history(values: list[float | None]) -> list[float]:
    """The best value so far after each trial (+∞ before the first feasible one)."""
    out, best = [], math.inf
    for v in values:
        if v is not None and v < best:
            best = v
        out.append(best)
    return out


def converged(history: list[float], improvement: float, min_trials: int = 3) -> bool:
    """Whether a best-so-far curve has converged: the best now improved by less than
    ``improvement`` (relative) on the best before the last third of the trials
    (``history[n − ⌊n/3⌋ − 1]``). Fewer than ``min_trials`` (and 3) trials, or no feasible
    trial before the last third, is not converged."""
    n = len(history)
    third = n // 3
    if third < 1 or n < min_trials:
        return False
    then, now = history[n - third - 1], history[-1]
    if not math.isfinite(then):
        return False
    if then == 0:
        return now == 0
    return (then - now) / abs(then) < improvement


def _with_bounds(setup: TuneSetup, bounds: dict[str, list[float]]) -> TuneSetup:
    dims = tuple(
        dataclasses.replace(d, spec=d.spec.model_copy(update={"low": bounds[d.name][0],
                                                              "high": bounds[d.name][1]}))
        if d.name in bounds else d
        for d in setup.dimensions
    )  # fmt: skip
    return dataclasses.replace(setup, dimensions=dims)


@contextlib.contextmanager
def _study(out: Path):
    """The study in ``out``, its connections closed afterwards (none is left open while the
    next step runs)."""
    import optuna

    from .study import STUDY_NAME, close
    from .study import storage as _storage

    storage = _storage(out)
    try:
        yield optuna.load_study(study_name=STUDY_NAME, storage=storage)
    finally:
        close(storage, out)


def _values(study) -> list[float | None]:
    from optuna.trial import TrialState

    done = sorted(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)),
                  key=lambda t: t.number)  # fmt: skip
    return [None if "reason" in t.user_attrs else t.values[0] for t in done]


def run_search(
    tune, out=None, trials: int | None = None, announce=None, step: int | None = None, **kwargs
):
    """Run a tune; with a ``search`` block, in steps with widening until converged or capped.

    Args:
        tune: A tune file or a shipped tune's name (as :func:`run_tune`), or a tune already
            validated (a TuneSetup): it is validated once, here, not again at every step.
        out: The tune's folder (rerun into it to resume, bounds and record included).
        trials: The trial cap (default: ``search.cap``; without ``search``, as run_tune).
        step: Trials per step (default: ``search.step``).
        announce: One-line messages (default: stderr).
        **kwargs: Passed to :func:`~impedance_lab.tune.engine.run_tune` (workers, seed, ...).

    Returns:
        (the last step's TuneResult, the summary dict of ``search.yaml`` or None).
    """
    import sys

    from .engine import _stem, run_tune
    from .loading import load_tune

    setup = tune if isinstance(tune, TuneSetup) else load_tune(tune)
    s = setup.spec.search
    if s is None:
        return run_tune(setup, out, trials=trials, announce=announce, **kwargs), None
    say = announce or (lambda m: print(m, file=sys.stderr, flush=True))
    if out is None:
        from ..outputs import default_out_dir

        out = default_out_dir(_stem(setup))
    out = Path(out)
    cap = trials if trials is not None else s.cap
    step = step if step is not None else s.step
    logs = {d.name: d.spec.log for d in setup.dimensions}
    bounds, record = _resumed(setup, out, bool(kwargs.get("restart")))
    n = min(max(step, record["steps"][-1]["trials"] if record["steps"] else 0), cap)
    while True:
        result = run_tune(setup, out, trials=n, announce=announce,
                          adjust=lambda su: _with_bounds(su, bounds), **kwargs)  # fmt: skip
        kwargs.pop("restart", None)
        with _study(out) as study:
            history = best_history(_values(study))
            moved = []
            if result.best_number is not None:
                moved = widen_step(s, logs, bounds, result.best_params, len(history), record,
                                   say)  # fmt: skip
            done = not moved and converged(history, s.improvement, 2 * step)
            record["steps"].append({"trials": len(history),
                                    "best": history[-1] if history else None,
                                    "widened": moved})  # fmt: skip
            study.set_user_attr(BOUNDS_KEY, bounds)
            study.set_user_attr(SEARCH_KEY, record)
        if done or len(history) >= cap:
            break
        n = min(len(history) + step, cap)
    return result, _summarize(out, s, history, cap, step, bool(done), bounds, record, say)


def _resumed(setup: TuneSetup, out: Path, restart: bool) -> tuple[dict, dict[str, Any]]:
    """(the ranges, the search's record): the tune file's, or those a study in ``out`` holds
    (a resumed search keeps its widened bounds and its record)."""
    by_name = {d.name: d for d in setup.dimensions}
    widen = setup.spec.search.widen if setup.spec.search is not None else {}
    bounds = {name: [by_name[name].spec.low, by_name[name].spec.high] for name in widen}
    record: dict[str, Any] = {"steps": [], "widenings": [], "stopped_by": []}
    if (out / "study.db").exists() and not restart:
        try:
            with _study(out) as study:
                attrs = study.user_attrs
            bounds = {k: list(v) for k, v in attrs.get(BOUNDS_KEY, bounds).items()}
            record = attrs.get(SEARCH_KEY, record)
        except Exception:
            pass
    return bounds, record


def _summarize(out: Path, s, history, cap, step, done, bounds, record, say) -> dict:
    """``search.yaml``'s summary, written atomically and told in one line."""
    summary = {
        "trials": len(history),
        "cap": cap,
        "step": step,
        "improvement": s.improvement,
        "converged": done,
        "best": history[-1] if history and math.isfinite(history[-1]) else None,
        "bounds": bounds,
        **record,
    }
    write_text_atomic(out / "search.yaml", yaml.safe_dump(summary, sort_keys=False))
    say(f"tune: search: {len(history)} trials, "
        + ("converged" if done else f"not converged (cap {cap})")
        + (f"; at a cap: {', '.join(record['stopped_by'])}" if record["stopped_by"] else ""))  # fmt: skip
    return summary

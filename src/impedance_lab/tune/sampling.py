"""The tune's sampler: the tune file's kind, its randomness derived per trial.

A seeded study draws the same trials whichever process asks them, first or after a resume:
each draw comes from a fresh sampler seeded by (seed, trial number, what is drawn).
"""

from __future__ import annotations

import math
import zlib

from .schema import TuneSpec
from .setup import TuneSetup

__all__ = ["derive", "sampler", "suggest"]


def derive(seed: int, number: int, what: str) -> int:
    """A seed in 0…2³²−1 for one draw of one trial: a function of (seed, trial number, what)
    only, so that a trial draws the same numbers whichever process asks it, first or after
    a resume."""
    import numpy as np

    entropy = [seed & 0xFFFFFFFFFFFFFFFF, number, zlib.crc32(what.encode("utf-8"))]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def _make_sampler(kind: str, seed: int, constant_liar: bool):
    import warnings

    import optuna

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Optuna's experimental-feature notices
        if kind == "random":
            return optuna.samplers.RandomSampler(seed=seed)
        if kind == "cmaes":
            return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
        return optuna.samplers.TPESampler(seed=seed, constant_liar=constant_liar)


def sampler(spec: TuneSpec, seed: int, in_flight: int):
    """The study's sampler: the tune file's kind, its randomness derived per trial.

    Each draw (a trial's joint "relative" sample, or one parameter's independent sample) is
    made by a fresh sampler of the file's kind seeded by :func:`derive` from (seed, trial
    number, what is drawn); everything else it uses is the study's history, which
    the loop makes the same in every run (trials are told in trial order, see
    :class:`~.window.Window`). So a resumed study asks the very trials an uninterrupted one would,
    instead of starting the seeded sequence again. TPE runs with the constant liar
    (running trials count as the worst) when several trials are in flight.
    """
    import optuna

    kind = spec.sampler.kind
    liar = in_flight > 1

    class TrialSeeded(optuna.samplers.BaseSampler):
        def __init__(self) -> None:
            self._base = _make_sampler(kind, seed, liar)

        def _at(self, trial, what: str):
            return _make_sampler(kind, derive(seed, trial.number, what), liar)

        def infer_relative_search_space(self, study, trial):
            return self._at(trial, "relative").infer_relative_search_space(study, trial)

        def sample_relative(self, study, trial, search_space):
            inner = self._at(trial, "relative")
            inner.infer_relative_search_space(study, trial)  # TPE keeps its groups from it
            return inner.sample_relative(study, trial, search_space)

        def sample_independent(self, study, trial, param_name, param_distribution):
            inner = self._at(trial, f"param:{param_name}")
            return inner.sample_independent(study, trial, param_name, param_distribution)

        def before_trial(self, study, trial) -> None:
            self._base.before_trial(study, trial)

        def after_trial(self, study, trial, state, values) -> None:
            self._base.after_trial(study, trial, state, values)

        def reseed_rng(self) -> None:  # the seeds are derived per trial: nothing to reseed
            pass

    return TrialSeeded()


def suggest(trial, setup: TuneSetup) -> dict[str, float]:
    values: dict[str, float] = {}
    for d in setup.dimensions:
        p = d.spec
        if p.integer:
            values[d.name] = trial.suggest_int(
                d.name, math.ceil(p.low), math.floor(p.high), log=p.log
            )
        else:
            values[d.name] = trial.suggest_float(d.name, p.low, p.high, log=p.log)
    return values

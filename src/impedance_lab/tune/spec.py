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

This module is the tune file's interface; each role is a module of its own: the schema
(:mod:`.schema`), reading a file (:mod:`.loading`), the one check against its config
(:mod:`.validate`, with :mod:`.dimensions`, :mod:`.loops`, :mod:`.search_block` and
:mod:`.metric_rules`), the validated tune (:mod:`.setup`), the options (:mod:`.options`) and
the errors (:mod:`.errors`).
"""

from __future__ import annotations

from .dimensions import start_values
from .errors import TuneError
from .loading import load_tune
from .metric_rules import LEAST, OBJECTIVE_METRICS, metric_problem
from .options import check_options, check_scheduler
from .schema import (
    MAX_SEED,
    MAX_TRIALS,
    ConstraintsSpec,
    LoopSpec,
    ObjectiveSpec,
    ParamSpec,
    RangeSpec,
    SamplerSpec,
    SearchSpec,
    TuneSpec,
)
from .setup import Dimension, TuneSetup
from .validate import prepare

__all__ = [
    "LEAST",
    "MAX_SEED",
    "MAX_TRIALS",
    "OBJECTIVE_METRICS",
    "ConstraintsSpec",
    "Dimension",
    "LoopSpec",
    "ObjectiveSpec",
    "ParamSpec",
    "RangeSpec",
    "SamplerSpec",
    "SearchSpec",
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

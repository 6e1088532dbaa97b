"""Tuning a config's gains with Optuna, each trial's scenarios on Dask.

    from impedance_lab.tune import run_tune
    result = run_tune("tuned_comparison/dac", out="runs/tune-dac", trials=60, workers=2)
    result.best_params, result.best_values

See :mod:`.spec` (the tune file), :mod:`.engine` (ask-and-tell on Dask, SQLite storage,
resume), :mod:`.worker` and :mod:`.cache` (a trial cell on a worker), :mod:`.objective`,
:mod:`.tables` (trials.parquet / trials.csv) and :mod:`.outputs` (best.yaml and figures).
Optuna is imported only when a tune runs (``pip install 'impedance_lab[tune]'``).
"""

from .engine import TuneResult, run_tune
from .errors import TuneError
from .loading import load_tune
from .schema import TuneSpec
from .setup import TuneSetup
from .validate import prepare

__all__ = ["TuneError", "TuneResult", "TuneSetup", "TuneSpec", "load_tune", "prepare", "run_tune"]

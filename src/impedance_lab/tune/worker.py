"""One trial cell (one trial in one scenario) as a Dask task, on a worker.

A cell never raises: a run that diverges, a config its bounds make unbuildable, or a bug in a
plug-in all come back as a row with its ``status`` and ``reason``, which makes the trial
infeasible rather than crashing the study.
"""

from __future__ import annotations

import os
import socket
import time
from typing import Any

__all__ = ["run_trial_cell"]


def run_trial_cell(
    trial: int, scenario: int, raw: dict, source: str, data_root: str
) -> dict[str, Any]:
    """Validate (cached), build (cached robots) and run one trial cell; its metrics as a row.

    Args:
        trial: Optuna's trial number.
        scenario: The scenario's index.
        raw: The cell's raw config mapping.
        source: The base config's path (for messages and relative paths).
        data_root: The driver's package-data folder (paths under it are translated).

    Returns:
        ``trial``, ``scenario``, every metric of :class:`~impedance_lab.metrics.Metrics`,
        ``wall_s`` (the cell's wall time [s]) and ``worker`` (host:pid); a cell whose user
        plug-in failed also has ``plugin_failure`` (its message, plug-in, hook and the
        user's own traceback frames as text).
    """
    from ..config import build_experiment
    from ..exceptions import ImpedanceLabError, PluginFailure
    from ..metrics import compute_metrics
    from ..resources import data_root as local_root
    from ..sweep.engine import _translate
    from .cache import cached_config, worker_robot_cache

    start = time.perf_counter()
    row: dict[str, Any] = {"trial": trial, "scenario": scenario}
    try:
        raw = _translate(raw, (data_root, str(local_root())))
        cfg = cached_config(raw, source)
        experiment = build_experiment(cfg, source, robot_cache=worker_robot_cache())
        row.update(compute_metrics(experiment.run()).as_dict())
    except PluginFailure as exc:  # the user's plug-in: the driver may stop the study
        row.update(status="error", reason=" ".join(str(exc).split()))
        row["plugin_failure"] = {
            "message": " ".join(str(exc).split()),
            "plugin": exc.plugin,
            "hook": exc.hook,
            "frames": exc.format_frames(),
        }
    except ImpedanceLabError as exc:
        row.update(status="error", reason=" ".join(str(exc).split()))
    except Exception as exc:  # a bug or a plug-in's own failure: the study goes on
        row.update(status="error", reason=f"{type(exc).__name__}: {' '.join(str(exc).split())}")
    row["wall_s"] = time.perf_counter() - start
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return row

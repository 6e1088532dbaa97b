"""The study in a tune's ``study.db``: its name, its storage (Optuna's RDB storage on SQLite)
and its finished trials (feasible or not).
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "FINGERPRINT_KEY",
    "IN_FLIGHT_KEY",
    "STUDY_NAME",
    "finished",
    "is_feasible",
    "storage",
]

#: The study's name inside ``study.db``.
STUDY_NAME = "tune"
#: The study user attribute holding the fingerprint (:mod:`.fingerprint`).
FINGERPRINT_KEY = "impedance_lab_fingerprint"
#: The study user attribute holding the number of trials in flight the study was run with.
IN_FLIGHT_KEY = "impedance_lab_in_flight"


def storage(out: Path):
    """The study's storage in ``out/study.db``."""
    import optuna

    return optuna.storages.RDBStorage(
        f"sqlite:///{(out / 'study.db').resolve()}",
        engine_kwargs={"connect_args": {"timeout": 60}},
    )


def finished(study) -> tuple[list, list]:
    """(finished trials: feasible or infeasible, the infeasible ones)."""
    from optuna.trial import TrialState

    counted = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    return counted, [t for t in counted if "reason" in t.user_attrs]


def is_feasible(trial) -> bool:
    """A finished trial whose every scenario ended ``ok`` within the constraints."""
    return "reason" not in trial.user_attrs

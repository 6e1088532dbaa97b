"""The study in a tune's ``study.db``: its name, its storage (Optuna's RDB storage on SQLite)
and its finished trials (feasible or not).
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "FINGERPRINT_KEY",
    "IN_FLIGHT_KEY",
    "STUDY_NAME",
    "best_text",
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


def best_text(study, n_obj: int) -> str:
    """The best so far as the progress line shows it (``—`` before any feasible trial)."""
    from optuna.trial import TrialState

    done = [
        t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)) if is_feasible(t)
    ]
    if not done:
        return "—"
    if n_obj == 1:
        return f"{min(t.values[0] for t in done):.4g}"
    return f"{len(done)} feasible"

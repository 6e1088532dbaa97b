"""The study in a tune's ``study.db``: its name, its storage (Optuna's RDB storage on SQLite)
and its finished trials (feasible or not).

* **The journal.** While a tune runs, ``study.db`` is in SQLite's WAL journal mode with
  ``synchronous=NORMAL`` (:func:`storage` with ``wal``): a commit appends to ``study.db-wal``
  instead of rewriting the database and its rollback journal with an fsync each, which makes
  the driver's few commits per trial several times cheaper. A commit survives a kill -9 of the
  tune (it is in the operating system's cache); a power failure may lose the last trials
  committed, never the database's consistency. At the end of every run that ends in Python
  (finished, Ctrl-C, SIGTERM, an error) :func:`close` checkpoints the WAL into ``study.db`` and
  switches it back to the rollback journal: the folder then holds ``study.db`` alone, as any
  SQLite reader expects. Only a kill -9 (or a crash) leaves ``study.db-wal`` and
  ``study.db-shm`` beside it; the next open recovers them (SQLite's own recovery).
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "FINGERPRINT_KEY",
    "IN_FLIGHT_KEY",
    "STUDY_NAME",
    "close",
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


def storage(out: Path, wal: bool = False):
    """The study's storage in ``out/study.db``; with ``wal``, every connection puts it in
    SQLite's WAL journal mode with ``synchronous=NORMAL`` (a running tune's; see the module's
    description, and :func:`close`)."""
    import optuna

    st = optuna.storages.RDBStorage(
        f"sqlite:///{(out / 'study.db').resolve()}",
        engine_kwargs={"connect_args": {"timeout": 60}},
    )  # the schema is made (or checked) in the file's own journal mode
    if wal:
        from sqlalchemy import event

        event.listen(st.engine, "connect", _wal)
        st.engine.dispose()  # the schema's connections: the next ones are made with _wal
    return st


def _wal(connection, _record) -> None:
    cursor = connection.cursor()
    try:
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA synchronous=NORMAL")
    finally:
        cursor.close()


def close(st, out: Path) -> bool:
    """Close the storage's connections, then checkpoint ``out/study.db``'s WAL into it and put
    it back in the rollback journal mode (``study.db-wal`` and ``study.db-shm`` removed).
    Returns whether it is so; it is not when another process holds ``study.db`` open (it
    stays consistent in WAL mode, and the next run's close switches it)."""
    import sqlite3
    import time

    st.remove_session()
    st.engine.dispose()
    if not (out / "study.db").is_file():
        return False
    mode = "wal"
    for _ in range(20):  # a reader's short look (its read transaction blocks the switch)
        try:
            db = sqlite3.connect(out / "study.db", timeout=10)
            try:
                mode = db.execute("PRAGMA journal_mode=DELETE").fetchone()[0]
            finally:
                db.close()
            break
        except sqlite3.OperationalError:  # "database is locked": not waited for by SQLite
            time.sleep(0.05)
        except sqlite3.Error:
            break
    return str(mode).lower() == "delete"


def finished(study) -> tuple[list, list]:
    """(finished trials: feasible or infeasible, the infeasible ones)."""
    from optuna.trial import TrialState

    counted = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    return counted, [t for t in counted if "reason" in t.user_attrs]


def is_feasible(trial) -> bool:
    """A finished trial whose every scenario ended ``ok`` within the constraints."""
    return "reason" not in trial.user_attrs

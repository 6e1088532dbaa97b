"""A tune's ``study.db`` read without Optuna, by SQLite, read-only: what the folder holds
(:class:`FolderState`), and every way the file can be damaged, refused naming it
(:func:`read_study`).
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

from .errors import TuneFolderDamaged
from .study import FINGERPRINT_KEY, IN_FLIGHT_KEY, STUDY_NAME

__all__ = ["FolderState", "read_study"]


class FolderState:
    """What a tune folder holds (read before anything is written).

    Attributes:
        exists: ``study.db`` exists (a study to resume).
        complete: Finished trials in it.
        fingerprint: The stored fingerprint (None for a new study, or an adoptable empty one).
        in_flight: The stored number of trials in flight (None if not stored).
        deferred: The database could not be opened read-only (a hot journal a killed tune
            left): its checks are made again, under the lock, by a read-write connection.
    """

    def __init__(self) -> None:
        self.exists = False
        self.complete = 0
        self.fingerprint: dict | None = None
        self.in_flight: int | None = None
        self.deferred = False


def _query(db: sqlite3.Connection, sql: str, args=()) -> list:
    return db.execute(sql, args).fetchall()


def read_study(path: Path, uri_mode: str = "ro") -> FolderState:
    """Open ``study.db`` (read-only by default) and read its fingerprint and trial count.

    Raises:
        TuneFolderDamaged: Not an SQLite database, damaged, not an Optuna study, or a study
            of another name.
    """
    state = FolderState()
    state.exists = True
    _check_header(path)
    uri = f"file:{path.resolve()}?mode={uri_mode}"
    try:
        db = sqlite3.connect(uri, uri=True, timeout=10)
    except sqlite3.Error as exc:
        raise TuneFolderDamaged(path, f"cannot be opened ({exc})") from None
    try:
        try:
            attrs, state.complete, n_trials = _read_rows(db, path)
        except sqlite3.DatabaseError as exc:
            text = str(exc)
            if uri_mode == "ro" and ("readonly" in text or "read-only" in text):
                state.deferred = True  # a hot journal only a writer can roll back
                return state
            raise TuneFolderDamaged(path, f"is a damaged SQLite database ({text})") from None
    finally:
        db.close()
    _read_attrs(state, attrs, n_trials, path)
    return state


def _check_header(path: Path) -> None:
    """The file is there, not empty, and an SQLite database."""
    try:
        with path.open("rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        raise TuneFolderDamaged(path, f"cannot be read ({exc.strerror or exc})") from None
    if not head:
        raise TuneFolderDamaged(path, "is empty (0 bytes): the study it held is lost")
    if not head.startswith(b"SQLite format 3\x00"):
        raise TuneFolderDamaged(path, "is not an SQLite database (damaged or another file)")


def _read_rows(db: sqlite3.Connection, path: Path) -> tuple[dict, int, int]:
    """(the study's user attributes, its finished trials, all its trials), from an intact
    Optuna database holding the study."""
    check = _query(db, "PRAGMA quick_check")
    if check != [("ok",)]:
        detail = " ".join(str(check[0][0]).split())[:120] if check else "no answer"
        raise TuneFolderDamaged(path, f"is a damaged SQLite database ({detail})")
    tables = {r[0] for r in _query(db, "SELECT name FROM sqlite_master WHERE type='table'")}
    needed = {"studies", "trials", "study_user_attributes", "version_info"}
    if not needed <= tables:
        raise TuneFolderDamaged(path, "is an SQLite database but not an Optuna study")
    studies = _query(db, "SELECT study_id, study_name FROM studies")
    ids = [sid for sid, name in studies if name == STUDY_NAME]
    if not ids:
        names = ", ".join(repr(n) for _, n in studies) or "none"
        raise TuneFolderDamaged(path, f"holds no study named {STUDY_NAME!r} (its studies: {names})")
    attrs = dict(
        _query(db, "SELECT key, value_json FROM study_user_attributes WHERE study_id = ?",
               (ids[0],))
    )  # fmt: skip
    complete = _query(
        db, "SELECT count(*) FROM trials WHERE study_id = ? AND state = 'COMPLETE'", (ids[0],)
    )[0][0]
    n_trials = _query(db, "SELECT count(*) FROM trials WHERE study_id = ?", (ids[0],))[0][0]
    return attrs, complete, n_trials


def _read_attrs(state: FolderState, attrs: dict, n_trials: int, path: Path) -> None:
    """The fingerprint and in-flight count into ``state``; a study with trials but no
    fingerprint is refused."""
    try:
        if FINGERPRINT_KEY in attrs:
            state.fingerprint = json.loads(attrs[FINGERPRINT_KEY])
        if IN_FLIGHT_KEY in attrs:
            state.in_flight = int(json.loads(attrs[IN_FLIGHT_KEY]))
    except (ValueError, TypeError):
        raise TuneFolderDamaged(path, "holds a fingerprint that is not readable") from None
    if state.fingerprint is None and n_trials:
        raise TuneFolderDamaged(
            path,
            f"holds {n_trials} trials but no fingerprint (not made by this version of "
            "impedance-lab tune): it cannot be told apart from another experiment",
        )

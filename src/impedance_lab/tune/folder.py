"""A tune's folder: what it may hold, its study's fingerprint (:mod:`.fingerprint`), and the
checks made before it is touched (``study.db`` itself read by :mod:`.study_db`).

* **Files.** ``DIR`` holds ``study.db`` (the Optuna study, the one source of truth),
  ``tune.yaml`` (the fingerprint, for people), the tables, ``best.yaml``, the figures, the
  lock file ``.lock`` and the studies a ``--restart`` moved aside (``previous-<UTC time>/``);
  hidden files (an atomic write's temporary file, a desktop's) are let be. SQLite's own
  files beside ``study.db`` are a tune's too: ``study.db-wal`` and ``study.db-shm`` while a
  tune runs (its WAL journal, :mod:`.study`) and after a kill -9 (the next open recovers
  them), ``study.db-journal`` after a kill -9 in a rollback-journal phase; they are moved
  aside with ``study.db`` and never without it, and one without ``study.db`` is refused.
  Anything else makes ``DIR`` "not a tune folder". None of these may be a symbolic link: a
  tune never follows a link out of ``DIR``.
* **Fingerprint.** What makes a study one experiment: the resolved base config (its package
  data paths written as ``<package data>``), the tune spec (params, scenarios, objective,
  constraints, sampler with the seed in force) and the versions of impedance_lab and Optuna.
  It is stored in ``study.db`` (a study user attribute) when the study is created; a resume
  whose fingerprint differs is refused naming the first key that changed.
* **Damage.** Every check here only reads (SQLite is opened read-only): a damaged ``study.db``
  or ``tune.yaml`` is refused naming the file, and nothing in ``DIR`` is rebuilt or
  overwritten.
"""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

import yaml

from .errors import TuneBusy, TuneError, TuneFolderDamaged, TuneMismatch
from .fingerprint import difference, fingerprint
from .study import FINGERPRINT_KEY, IN_FLIGHT_KEY
from .study_db import FolderState, read_study

__all__ = [
    "FINGERPRINT_KEY",
    "IN_FLIGHT_KEY",
    "TUNE_FILES",
    "FolderState",
    "TuneBusy",
    "TuneFolderDamaged",
    "TuneMismatch",
    "check_entries",
    "check_in_flight",
    "difference",
    "fingerprint",
    "inspect_folder",
    "move_aside",
    "read_study",
]

#: The files a tune writes into its folder.
TUNE_FILES = (
    "study.db",
    "tune.yaml",
    "trials.parquet",
    "trials.csv",
    "best.yaml",
    "history.png",
    "pareto.png",
    "importance.png",
    "search.yaml",
)
_RESULTS = ("trials.parquet", "trials.csv", "best.yaml")
_SQLITE_SIDE = ("study.db-journal", "study.db-wal", "study.db-shm")
_ASIDE = "previous-"


def _lstat(path: Path) -> os.stat_result | None:
    try:
        return path.lstat()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise TuneFolderDamaged(path, f"cannot be examined ({exc.strerror or exc})") from None


def _read_only(path: Path, st: os.stat_result) -> bool:
    """No write permission for anyone (as root too), or none for this user."""
    return not st.st_mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH) or not os.access(
        path, os.W_OK
    )


def check_entries(out: Path, restart: bool = False) -> None:
    """DIR is a folder holding only a tune's files, none of them a link or of the wrong type
    (for ``restart``, which moves them aside by renames that never follow a link, only the
    lock file is checked so: a damaged study can always be moved aside)."""
    st = _lstat(out)
    if st is None:
        return
    if not out.is_dir():
        raise TuneError(f"{out} is a file, not a tune folder; choose another --out")
    try:
        names = sorted(os.listdir(out))
    except OSError as exc:
        raise TuneFolderDamaged(out, f"cannot be listed ({exc.strerror or exc})") from None
    ours = set(TUNE_FILES) | set(_SQLITE_SIDE) | {".lock"}
    foreign = [
        n for n in names if n not in ours and not n.startswith(_ASIDE) and not n.startswith(".")
    ]
    if foreign:
        if "study.db" not in names and "tune.yaml" not in names:
            raise TuneError(
                f"{out} exists and is not a tune folder (it holds {foreign[0]}); choose another "
                "--out"
            )
        raise TuneFolderDamaged(
            out / foreign[0], "is not a file a tune writes", "move it out of the tune folder"
        )
    for name in [".lock"] if restart else [*TUNE_FILES, *_SQLITE_SIDE, ".lock"]:
        path = out / name
        st = _lstat(path)
        if st is None:
            continue
        if stat.S_ISLNK(st.st_mode):
            target = os.readlink(path)
            where = "a dangling symbolic link" if not path.exists() else "a symbolic link"
            raise TuneFolderDamaged(
                path,
                f"is {where} (to {target}); a tune never follows a link out of its folder",
            )
        if stat.S_ISDIR(st.st_mode):
            raise TuneFolderDamaged(path, "is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise TuneFolderDamaged(path, "is not a regular file")


def _check_tune_yaml(out: Path) -> None:
    path = out / "tune.yaml"
    if not path.exists():
        return
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError, OSError) as exc:
        reason = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise TuneFolderDamaged(path, f"is damaged (not readable YAML: {reason})") from None
    if not isinstance(data, dict) or not isinstance(data.get("tune"), dict):
        got = "empty" if data is None else f"a {type(data).__name__}"
        raise TuneFolderDamaged(
            path, f"is damaged (expected a mapping with 'tune:' and 'fingerprint:', got {got})"
        )


def inspect_folder(out: Path, new: dict) -> FolderState:
    """Check ``out`` before anything is written (reads only); returns what it holds.

    Raises:
        TuneError: ``out`` is a file or another tool's folder.
        TuneFolderDamaged: A damaged, missing, empty, linked or read-only file of a tune.
        TuneMismatch: Its study is another experiment (the first differing key named).
    """
    check_entries(out)
    state = FolderState()
    if not out.exists():
        return state
    _check_tune_yaml(out)
    db = out / "study.db"
    results = [n for n in (*_RESULTS, "tune.yaml", *_SQLITE_SIDE) if (out / n).exists()]
    if not db.exists():
        if results:
            shown = ", ".join(results)
            raise TuneFolderDamaged(
                db, f"is missing beside the tune's {shown} (its trials are not there to resume)"
            )
        return state
    st = db.stat()
    if st.st_size == 0:
        raise TuneFolderDamaged(db, "is empty (0 bytes): the study it held is lost")
    for path, what in ((db, "study.db"), (out, "the tune folder")):
        if _read_only(path, path.stat()):
            raise TuneFolderDamaged(
                path, f"is read-only ({what} must be writable to resume the study)",
                "make it writable, or choose another --out",
            )  # fmt: skip
    state = read_study(db)
    if state.fingerprint is not None:
        diff = difference(state.fingerprint, new)
        if diff is not None:
            raise TuneMismatch(db, *diff)
    return state


def move_aside(out: Path) -> Path | None:
    """Move the study and every file of the tune in ``out`` into ``out/previous-<UTC time>/``
    (one rename each, nothing deleted); returns that folder (None if there was nothing)."""
    present = [n for n in (*TUNE_FILES, *_SQLITE_SIDE) if os.path.lexists(out / n)]
    if not present:
        return None
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    aside = out / f"{_ASIDE}{stamp}"
    k = 1
    while os.path.lexists(aside):
        k += 1
        aside = out / f"{_ASIDE}{stamp}-{k}"
    aside.mkdir()
    for name in present:
        os.rename(out / name, aside / name)
    return aside


def check_in_flight(db: Path, stored: int | None, given: int | None) -> None:
    """Refuse an explicit ``--in-flight`` other than the one the study was run with."""
    if stored is not None and given is not None and given != stored:
        raise TuneMismatch(
            db,
            "in_flight",
            f"{stored} there, --in-flight {given} now: the sampler's sequence depends on it",
        )

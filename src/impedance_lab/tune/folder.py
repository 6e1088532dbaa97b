"""A tune's folder: what it may hold, its study's fingerprint, and the checks made before it is
touched.

* **Files.** ``DIR`` holds ``study.db`` (the Optuna study, the one source of truth),
  ``tune.yaml`` (the fingerprint, for people), the tables, ``best.yaml``, the figures, the
  lock file ``.lock`` and the studies a ``--restart`` moved aside (``previous-<UTC time>/``);
  hidden files (an atomic write's temporary file, a desktop's) are let be. Anything else
  makes ``DIR`` "not a tune folder". None of these may be a symbolic link: a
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

import json
import os
import sqlite3
import stat
import time
from pathlib import Path
from typing import Any

import yaml

from .spec import TuneError, TuneSetup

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

#: The study user attribute holding the fingerprint.
FINGERPRINT_KEY = "impedance_lab_fingerprint"
#: The study user attribute holding the number of trials in flight the study was run with.
IN_FLIGHT_KEY = "impedance_lab_in_flight"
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
_STUDY_NAME = "tune"


class TuneFolderDamaged(TuneError):
    """A file of a tune folder that cannot be used as it is (nothing is rebuilt over it).

    Attributes:
        path: The file.
        reason: What is wrong with it.
    """

    def __init__(self, path: str | Path, reason: str, advice: str | None = None) -> None:
        self.path, self.reason = str(path), reason
        advice = advice or (
            "move it away, or rerun with --restart (it moves the old study aside), or choose "
            "another --out"
        )
        super().__init__(f"{path} {reason}; {advice}")


class TuneMismatch(TuneError):
    """A resume whose fingerprint differs from the study's: another experiment.

    Attributes:
        path: The study's database.
        key: The first key that differs (dotted).
    """

    def __init__(self, path: str | Path, key: str, detail: str) -> None:
        self.path, self.key = str(path), key
        super().__init__(
            f"{path} is another experiment: {key} differs ({detail}); resume with the same "
            "tune file, config and seed, choose another --out, or rerun with --restart (the "
            "old study is moved aside, never deleted)"
        )


class TuneBusy(TuneError):
    """Another tune is running into the same folder (it holds the folder's lock file).

    Attributes:
        path: The tune folder.
        pid: The process holding the lock, when known.
    """

    def __init__(self, path: str | Path, pid: int | None) -> None:
        self.path, self.pid = str(path), pid
        who = f" (process {pid})" if pid else ""
        super().__init__(
            f"{path} is in use by another tune{who}; wait for it to end, or choose another --out"
        )


def _short(value: Any) -> str:
    text = json.dumps(value, default=str)
    return text if len(text) <= 60 else text[:57] + "..."


def _json(data: Any) -> Any:
    return json.loads(json.dumps(data, default=str))


def fingerprint(setup: TuneSetup, seed: int) -> dict:
    """The study's fingerprint: resolved base config, tune spec, seed and versions."""
    import optuna

    from .. import __version__
    from ..config import validate_config
    from ..resources import data_root
    from ..sweep.engine import _translate

    cfg = validate_config(setup.base, str(setup.config_path))
    resolved = _translate(cfg.model_dump(mode="json"), (str(data_root()), "<package data>"))
    spec = setup.spec.model_dump(mode="json", by_alias=True)
    spec["sampler"]["seed"] = seed
    tune = {k: spec[k] for k in ("params", "scenarios", "objective", "constraints", "sampler")}
    if spec.get("loops"):  # a bandwidth space (absent: the fingerprint of raw gains, as before)
        tune["loops"] = spec["loops"]
    return _json(
        {
            "config": resolved,
            "tune": tune,
            "impedance_lab": __version__,
            "optuna": optuna.__version__,
        }
    )


def difference(old: Any, new: Any, where: str = "") -> tuple[str, str] | None:
    """The first dotted key at which ``old`` and ``new`` differ, and both values (or None)."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in [*old, *(k for k in new if k not in old)]:
            sub = f"{where}.{key}" if where else str(key)
            if key not in new:
                return sub, f"{_short(old[key])} there, absent now"
            if key not in old:
                return sub, f"absent there, {_short(new[key])} now"
            found = difference(old[key], new[key], sub)
            if found:
                return found
        return None
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            found = difference(a, b, f"{where}[{i}]")
            if found:
                return found
        return None
    if old == new:
        return None
    return where or "(top level)", f"{_short(old)} there, {_short(new)} now"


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
    try:
        with path.open("rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        raise TuneFolderDamaged(path, f"cannot be read ({exc.strerror or exc})") from None
    if not head:
        raise TuneFolderDamaged(path, "is empty (0 bytes): the study it held is lost")
    if not head.startswith(b"SQLite format 3\x00"):
        raise TuneFolderDamaged(path, "is not an SQLite database (damaged or another file)")
    uri = f"file:{path.resolve()}?mode={uri_mode}"
    try:
        db = sqlite3.connect(uri, uri=True, timeout=10)
    except sqlite3.Error as exc:
        raise TuneFolderDamaged(path, f"cannot be opened ({exc})") from None
    try:
        try:
            check = _query(db, "PRAGMA quick_check")
            if check != [("ok",)]:
                detail = " ".join(str(check[0][0]).split())[:120] if check else "no answer"
                raise TuneFolderDamaged(path, f"is a damaged SQLite database ({detail})")
            tables = {r[0] for r in _query(db, "SELECT name FROM sqlite_master WHERE type='table'")}
            needed = {"studies", "trials", "study_user_attributes", "version_info"}
            if not needed <= tables:
                raise TuneFolderDamaged(path, "is an SQLite database but not an Optuna study")
            studies = _query(db, "SELECT study_id, study_name FROM studies")
            ids = [sid for sid, name in studies if name == _STUDY_NAME]
            if not ids:
                names = ", ".join(repr(n) for _, n in studies) or "none"
                raise TuneFolderDamaged(
                    path, f"holds no study named {_STUDY_NAME!r} (its studies: {names})"
                )
            attrs = dict(
                _query(
                    db,
                    "SELECT key, value_json FROM study_user_attributes WHERE study_id = ?",
                    (ids[0],),
                )
            )
            state.complete = _query(
                db,
                "SELECT count(*) FROM trials WHERE study_id = ? AND state = 'COMPLETE'",
                (ids[0],),
            )[0][0]
            n_trials = _query(db, "SELECT count(*) FROM trials WHERE study_id = ?", (ids[0],))[0][0]
        except sqlite3.DatabaseError as exc:
            text = str(exc)
            if uri_mode == "ro" and ("readonly" in text or "read-only" in text):
                state.deferred = True  # a hot journal only a writer can roll back
                return state
            raise TuneFolderDamaged(path, f"is a damaged SQLite database ({text})") from None
    finally:
        db.close()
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
    return state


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
    results = [n for n in _RESULTS if (out / n).exists()]
    if not db.exists():
        if results or (out / "tune.yaml").exists():
            shown = ", ".join([*results, *(["tune.yaml"] if (out / "tune.yaml").exists() else [])])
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

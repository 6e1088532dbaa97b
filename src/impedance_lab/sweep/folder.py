"""A sweep's folder: its lock, its stored cells (one file per finished cell), its checks.

Each finished cell is written at once to ``DIR/cells/<key>.json`` by a temporary file and a
rename, so an interrupted sweep loses no finished cell and leaves no partial row; a damaged
cell file is named in a warning and its cell runs again. ``DIR/.lock`` is held while a sweep
(or a tune) runs into the folder.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Callable
from pathlib import Path

import yaml

from ..exceptions import SweepBusy, SweepFolderDamaged
from ..outputs import write_text_atomic
from .spec import Cell, SweepError
from .table import read_stored


def _write_cell(cells_dir: Path, row: dict) -> None:
    write_text_atomic(cells_dir / f"{row['key']}.json", json.dumps(row, default=str) + "\n")


def _check_folder(out: Path, spec_text: str) -> None:
    """Refuse a folder holding another sweep, a damaged sweep.yaml, or no sweep at all (reads
    only)."""
    existing = out / "sweep.yaml"
    if existing.is_file():
        try:
            old = yaml.safe_load(existing.read_text(encoding="utf-8"))
        except (yaml.YAMLError, UnicodeDecodeError, OSError) as exc:
            reason = " ".join(str(exc).split())[:160] or type(exc).__name__
            raise SweepFolderDamaged(str(existing), f"not readable YAML: {reason}") from None
        if not isinstance(old, dict) or not isinstance(old.get("sweep"), dict):
            got = "empty" if old is None else f"a {type(old).__name__}"
            raise SweepFolderDamaged(str(existing), f"expected a mapping with 'sweep:', got {got}")
        new = yaml.safe_load(spec_text)
        if old.get("sweep") != new.get("sweep"):
            raise SweepError(
                f"{out} holds another sweep (its sweep.yaml differs); choose another --out"
            )
    elif out.is_file():
        raise SweepError(f"{out} is a file, not a sweep folder; choose another --out")
    elif out.exists() and any(p.name not in ("cells", ".lock") for p in out.iterdir()):
        raise SweepError(f"{out} exists and is not a sweep folder; choose another --out")


def _holder(lock: Path) -> int | None:
    """The process holding ``lock`` (a sweep running into its folder), or None."""
    import fcntl

    try:
        fd = os.open(lock, os.O_RDONLY)
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            text = os.read(fd, 32).decode("ascii", "replace").strip()
            return int(text) if text.isdigit() else -1
        fcntl.flock(fd, fcntl.LOCK_UN)
        return None
    finally:
        os.close(fd)


@contextlib.contextmanager
def _locked(out: Path, busy=None, stale=None):
    """Hold ``out/.lock`` (an advisory lock the system releases when this process ends, even
    killed): a second sweep into ``out`` at once is refused.

    The file holds the holder's process id while it runs and is emptied when it ends, so a
    process id found in a lock this process could take is one a killed process left:
    ``stale(pid)`` is called with it. ``busy(pid)`` makes the error for a lock in use
    (default :class:`SweepBusy`). The lock file is never followed through a symbolic link.
    """
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    fd = os.open(out / ".lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    held = False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            text = os.read(fd, 32).decode("ascii", "replace").strip()
            pid = int(text) if text.isdigit() else None
            raise (busy(pid) if busy else SweepBusy(str(out), pid)) from None
        held = True
        text = os.read(fd, 32).decode("ascii", "replace").strip()
        if text.isdigit() and stale is not None:
            stale(int(text))
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield
    finally:
        if held:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)  # ended, not killed: no stale process id left behind
        os.close(fd)


def _finished(cells_dir: Path, cells: list[Cell], warn: Callable[[str], None]) -> set[str]:
    """Keys of the cells whose row is stored whole; a damaged row file is named in a warning
    and its cell counts as not done (it runs again and its file is replaced)."""
    if not cells_dir.is_dir():
        return set()
    present = {e.name[:-5] for e in os.scandir(cells_dir) if e.name.endswith(".json")}
    done = set()
    for cell in cells:
        if cell.key not in present:
            continue
        path = cells_dir / f"{cell.key}.json"
        _, problem = read_stored(path)
        if problem:
            warn(f"sweep: warning: {path} is damaged ({problem}); cell {cell.index} runs again")
            continue
        done.add(cell.key)
    return done

"""What a tune refuses: a tune file, a tune folder or a tune option that cannot be used.

Every message is one line naming the dotted key (a tune file's), the file (a tune folder's) or
the option (``--trials``); :func:`fail` words a tune file's.
"""

from __future__ import annotations

from pathlib import Path

from ..exceptions import ConfigError, ImpedanceLabError

__all__ = ["TuneBusy", "TuneError", "TuneFolderDamaged", "TuneMismatch", "fail", "first_problem"]


class TuneError(ImpedanceLabError):
    """A tune file, a tune folder or a tune option that cannot be used."""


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


def fail(where: str, key: str, msg: str) -> TuneError:
    """The error of tune file ``where`` at dotted ``key`` (none: the file as a whole)."""
    return TuneError(f"tune file {where}: {key}: {msg}" if key else f"tune file {where}: {msg}")


def first_problem(exc: ImpedanceLabError) -> str:
    """The first problem of a config's error, as one line (``key: message``)."""
    if isinstance(exc, ConfigError) and exc.problems:
        key, msg = exc.problems[0]
        return f"{key}: {msg}" if key else msg
    return " ".join(str(exc).split())

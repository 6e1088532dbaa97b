"""Ctrl-C and SIGTERM that are never lost.

The CLI's handlers raise where the program is (``KeyboardInterrupt``, or
:class:`~impedance_lab.exceptions.Terminated` for SIGTERM), so a run unwinds and removes its
half-written outputs. Python drops an exception raised inside a ``__del__`` or a weakref
callback ("Exception ignored in …") and goes on: a signal that lands there (SQLAlchemy's and
Dask's clean-ups run such callbacks all the time in a tune) would be lost, and the tune would
run to its end. So each handler also records its signal, and a long loop calls
:func:`raise_pending` between steps to raise it again.
"""

from __future__ import annotations

import signal
from typing import NoReturn

from .exceptions import Terminated

__all__ = ["clear", "on_sigint", "on_sigterm", "raise_pending"]

_pending: list[int] = []


def clear() -> None:
    """Forget recorded signals (a new command starts)."""
    _pending.clear()


def on_sigint(signum: int, frame) -> NoReturn:
    """SIGINT: record it, then raise ``KeyboardInterrupt`` as Python's own handler does."""
    _pending.append(signum)
    raise KeyboardInterrupt


def on_sigterm(signum: int, frame) -> NoReturn:
    """SIGTERM: record it, then raise :class:`Terminated` (exit code 128 + signum)."""
    _pending.append(signum)
    raise Terminated(128 + signum)


def raise_pending() -> None:
    """Raise the last recorded signal again, if any (its first exception may have been
    swallowed); a no-op otherwise."""
    if not _pending:
        return
    signum = _pending[-1]
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Terminated(128 + signum)

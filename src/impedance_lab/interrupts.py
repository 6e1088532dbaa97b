"""Ctrl-C and SIGTERM that are never lost.

The CLI's handlers raise where the program is (``KeyboardInterrupt``, or
:class:`~impedance_lab.exceptions.Terminated` for SIGTERM), so a run unwinds and removes its
half-written outputs. Python drops an exception raised inside a ``__del__`` or a weakref
callback ("Exception ignored in …") and goes on: a signal that lands there (SQLAlchemy's and
Dask's clean-ups run such callbacks all the time in a tune) would be lost, and the tune would
run to its end. So each handler also records its signal, and a long loop calls
:func:`raise_pending` between steps to raise it again.

Once a signal is recorded, the event loops' own error logs (tornado's and asyncio's "Exception
in callback …") are dropped by :func:`quiet_teardown`'s filter: they come from Dask's clean-up
racing the interrupt (distributed 2026.11's ``sync`` cancels a future it has not made yet), and
the user, who asked the program to stop, gets the one line "interrupted" and no traceback.
"""

from __future__ import annotations

import logging
import signal
from typing import NoReturn

from .exceptions import Terminated

__all__ = ["clear", "on_sigint", "on_sigterm", "quiet_teardown", "raise_pending"]

#: The loggers an event loop reports a failed callback on.
LOOP_LOGGERS = ("tornado.application", "asyncio")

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


class _AfterInterrupt(logging.Filter):
    """Drop a record once a signal is recorded (the loop's teardown noise); pass it otherwise."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not _pending


_FILTER = _AfterInterrupt()


def quiet_teardown() -> None:
    """Install, once, the filter that silences the event loops' error logs after Ctrl-C or
    SIGTERM (see the module's docstring); they are logged as before while no signal is
    recorded."""
    for name in LOOP_LOGGERS:
        logger = logging.getLogger(name)
        if _FILTER not in logger.filters:
            logger.addFilter(_FILTER)

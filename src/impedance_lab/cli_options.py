"""The options several ``impedance-lab`` subcommands share (``--host``, ``--exit-after``,
``--safe``, ``--workers``' warning), the parser class whose usage mistakes are one line and
exit 2, and the number type of the options.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import NoReturn

from .cli_help import PROG

__all__: list[str] = []

EXIT_USER_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line and exit 2 (no usage block)."""

    def error(self, message: str) -> NoReturn:
        print(f"{PROG}: error: {message} (see '{self.prog} --help')", file=sys.stderr)
        raise SystemExit(EXIT_USER_ERROR)


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def _add_host(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="address the meshcat viewer binds (default 127.0.0.1: this machine only; "
        "0.0.0.0 exposes it to the network)",
    )


def _add_exit_after(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--exit-after",
        type=_number,
        metavar="SECONDS",
        help="stop serving the viewer after this many seconds, whatever happened (for tests "
        "and scripts)",
    )


def add_set(parser) -> None:
    """``--set KEY=VALUE`` (repeatable): a config override, VALUE in YAML (into ``overrides``)."""
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, VALUE in YAML, e.g. --set controller.K1=[4000,4000]",
    )


def _add_safe(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--safe",
        action="store_true",
        help="run only registered plug-ins (entry points): refuse a config that names code by "
        "file (./x.py:Class) or import path; also IMPEDANCE_LAB_SAFE=1",
    )


def _cpu_count() -> int:
    """CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _warn_workers(workers: int | None) -> None:
    """A warning on stderr when ``--workers`` asks for more processes than there are cores."""
    cores = _cpu_count()
    if workers is not None and workers > cores:
        print(
            f"{PROG}: warning: --workers {workers} is more than the {cores} CPU core"
            f"{'s' if cores != 1 else ''} this machine gives this process; the workers will "
            "share them (no faster, more memory)",
            file=sys.stderr,
        )

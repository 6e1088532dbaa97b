"""A tune's options, checked before anything is read or written: ``--trials``, ``--workers``,
``--seed`` (:func:`check_options`) and the scheduler (:func:`check_scheduler`).
"""

from __future__ import annotations

from ..config.errors import short_repr
from .errors import TuneError
from .schema import MAX_SEED, MAX_TRIALS

__all__ = ["check_options", "check_scheduler"]


def check_options(
    trials: int | None = None, workers: int | None = None, seed: int | None = None
) -> None:
    """``--trials`` (1 to :data:`MAX_TRIALS`), ``--workers`` (at least 1) and ``--seed``
    (0 to :data:`MAX_SEED`), before anything is read or written.

    Raises:
        TuneError: One line naming the option.
    """
    for option, value in (("--trials", trials), ("--workers", workers), ("--seed", seed)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
            raise TuneError(f"{option}: must be an integer (got {short_repr(value)})")
    if trials is not None and trials < 1:
        raise TuneError(f"--trials: must be at least 1 (got {trials})")
    if trials is not None and trials > MAX_TRIALS:
        raise TuneError(
            f"--trials: at most {MAX_TRIALS} (got {trials}), the cap of a tune file's trials"
        )
    if workers is not None and workers < 1:
        raise TuneError(f"--workers: must be at least 1 (got {workers})")
    if seed is not None and not 0 <= seed <= MAX_SEED:
        raise TuneError(
            f"--seed: must be in 0..{MAX_SEED} (a 32-bit seed, as Optuna's samplers take; "
            f"got {seed})"
        )


def check_scheduler(scheduler: str | None, timeout: float | None = None) -> None:
    """The scheduler in force (``scheduler``, else ``DASK_SCHEDULER_ADDRESS``; none: a local
    cluster) is a well-formed address that answers as a Dask scheduler within ``timeout`` [s]
    (default the sweep's 20 s), before anything is written.

    Raises:
        SchedulerError: One line naming ``--scheduler`` or ``DASK_SCHEDULER_ADDRESS``.
    """
    from ..sweep.engine import CONNECT_TIMEOUT, _probe, _scheduler_address, check_address

    given = _scheduler_address(scheduler)
    if given is None:
        return
    address, source = given
    scheme, host, port = check_address(address, source)
    if scheme == "tcp":
        _probe(address, source, host, port, CONNECT_TIMEOUT if timeout is None else timeout)

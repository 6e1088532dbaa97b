"""Many experiments' compiled loops at once, on C++ threads without the GIL.

:func:`run_experiments` is what a sweep's task and a tune's trial run: each experiment is
compiled (:func:`~impedance_lab.simulation.compiled.prepare`), the compiled loops run together
through ``_engine.loop.simulate_batch`` on ``threads`` C++ threads, and each log becomes the
same :class:`~impedance_lab.simulation.result.Result` as :meth:`Experiment.run` gives: a loop's
log does not depend on the thread that ran it or on the other loops (``tests/test_batch.py``),
so every result equals the single run's bit for bit (only the wall-time columns differ, as
they do between two single runs).

An experiment the compiled engine cannot run (a part without ``to_compiled``, the Python
engine asked for) or whose controller is written in Python (it needs the GIL every period)
runs alone with :meth:`Experiment.run`, as today.
"""

from __future__ import annotations

import time
from typing import Any

from .experiment import Experiment
from .result import Result

__all__ = ["run_experiments"]


def _batchable(prepared: Any) -> bool:
    """A prepared loop simulate_batch takes: its controller is one of the engine's own laws
    (a controller written in Python is hosted in a Python subclass and needs the GIL)."""
    engine = prepared.ctx.engine
    controller = prepared.loop.controller
    return type(controller).__module__.startswith(engine.__name__)


def _prepare_all(experiments: list[Experiment]) -> tuple[list, list]:
    """(prepared loop or None per experiment, an exception raised while compiling or None)."""
    from .compiled import prepare

    prepared: list = [None] * len(experiments)
    errors: list = [None] * len(experiments)
    for i, exp in enumerate(experiments):
        if exp.engine != "compiled":
            continue
        try:
            p = prepare(exp)
        except Exception as exc:  # an input the engine refuses: this experiment's own error
            errors[i] = exc
            continue
        if not isinstance(p, str) and _batchable(p):
            prepared[i] = p
    return prepared, errors


def run_experiments(
    experiments: list[Experiment], threads: int = 1
) -> list[Result | BaseException]:
    """Run every experiment; its :class:`Result` (or the exception its run raised), in order.

    Args:
        experiments: Built experiments (each built apart: no two share a part).
        threads: C++ threads for the compiled loops (one per core given to the caller).

    Each compiled result's ``sim_wall_s`` [s] is its compile time plus an equal share of the
    batch's wall time. A KeyboardInterrupt or SystemExit raised by a signal handler during
    the batch propagates (every loop stops within 1000 periods).
    """
    prepared, errors = _prepare_all(experiments)
    out: list[Result | BaseException] = list(errors)
    batch = [i for i, p in enumerate(prepared) if p is not None]
    logs: dict[int, Any] = {}
    if batch:
        engine = prepared[batch[0]].ctx.engine
        start = time.perf_counter()
        try:
            loops = [prepared[i].loop for i in batch]
            if hasattr(engine.loop, "simulate_batch"):
                got = engine.loop.simulate_batch(loops, max(threads, 1))
            else:  # an engine built before simulate_batch: the same logs, one after another
                got = [engine.loop.simulate(loop) for loop in loops]
        except (KeyboardInterrupt, SystemExit):
            raise
        except Exception:  # one loop raised: each runs alone below, for its own error
            got = None
        share = (time.perf_counter() - start) / len(batch)
        if got is not None:
            from .compiled import _run_log
            from .log import build_result

            for i, log in zip(batch, got, strict=True):
                p = prepared[i]
                p.ctx.run_finished()
                run_log = _run_log(p.ctx, p.loop, log, p.build_seconds + share)
                out[i] = build_result(p.ctx.experiment, run_log, "compiled")
                logs[i] = log
    for i, exp in enumerate(experiments):
        if out[i] is not None or i in logs:
            continue
        try:
            out[i] = exp.run()
        except (KeyboardInterrupt, SystemExit):
            raise
        except Exception as exc:
            out[i] = exc
    return out

"""The engine-choosing run: the compiled loop when every part compiles, else the Python one.

:func:`run` is what :meth:`Experiment.run <impedance_lab.simulation.experiment.Experiment.run>`
calls. It is the one module that imports both engines (:mod:`.simulator`, the readable
specification, and :mod:`.compiled`); neither of them, nor :mod:`.experiment`, imports it, so
the simulation modules import one another without a circle (``tests/test_compiled.py`` checks
it, imports inside functions included).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..exceptions import ConfigError
from .budget import memory_problem
from .compiled import prepare
from .experiment import RUNNER, Experiment
from .result import Result
from .simulator import simulate

__all__ = ["check_memory", "run"]


def check_memory(exp: Experiment, engine: str) -> None:
    """Refuse (ConfigError on ``simulation.dt``) a run whose log cannot fit in memory on
    ``engine`` (see :mod:`.budget`)."""
    robot = exp.plant.robot
    problem = memory_problem(exp.steps, robot.nv, robot.n_task, engine, exp.plant.substeps)
    if problem is not None:
        raise ConfigError([("simulation.dt", problem)])


def run(
    exp: Experiment, observer: Callable[[float, np.ndarray, float], None] | None = None
) -> Result:
    """Simulate ``exp`` on its ``engine``: ``compiled`` runs the C++ loop when every part has a
    ``to_compiled`` (else the Python loop, ``meta["engine"]`` saying why), ``python`` always
    the Python loop (:func:`~.simulator.simulate`, the specification)."""
    if exp.engine == "compiled":
        prepared = prepare(exp, observer)
        if not isinstance(prepared, str):
            return prepared.run()
        if exp.whole is not None:  # a group's cell shares parts: the Python loop gets its own
            return run(exp.whole(), observer)
        check_memory(exp, "python")  # the Python loop's log needs more than the compiled
        result = simulate(exp, observer)
        result.meta["engine"] = f"python ({prepared})"
        return result
    return simulate(exp, observer)


RUNNER[:] = [run]

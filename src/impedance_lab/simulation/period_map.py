"""The loop's one-period map on either engine: :func:`period_map` (issue 30).

:mod:`.period_map_python` holds the map on the Python engine (its module docstring describes
the state vector z, ``step_from``, ``states_at`` and the noise), :mod:`.period_map_compiled`
the same map stepped by the compiled loop; this module chooses between them.
"""

from __future__ import annotations

from ..exceptions import ConfigError
from ..state import GROUPS
from .experiment import Experiment
from .period_map_compiled import CompiledPeriodMap
from .period_map_python import PeriodMap, StateSamples

__all__ = ["ENGINES", "GROUPS", "CompiledPeriodMap", "PeriodMap", "StateSamples", "period_map"]

#: The engines a map runs on.
ENGINES = ("python", "compiled")


def period_map(experiment: Experiment, engine: str = "python") -> PeriodMap:
    """The one-period map of ``experiment``'s loop on ``engine`` (``python`` | ``compiled``).

    Raises:
        ConfigError: An unknown engine.
        NotCompilable: ``compiled`` with a part that has no compiled state (naming it).
    """
    if engine == "python":
        return PeriodMap(experiment)
    if engine == "compiled":
        return CompiledPeriodMap(experiment)
    raise ConfigError([("engine", f"expected one of {', '.join(ENGINES)}, got {engine!r}")])

"""An explicit cache of robot models and base parameterizations, passed to the config builder.

Loading a robot (parsing the URDF, building Pinocchio's model) and identifying the IAC's base
parameters (QR over random states) cost several times a short run on small arms. A caller that
builds many experiments of the same robots (a tune worker) hands one :class:`RobotCache` to
:func:`~impedance_lab.config.build_experiment`; without one (the default) nothing is cached.
Nothing global is patched: threads may share one cache (its tables are guarded by a lock) or
use their own.
"""

from __future__ import annotations

import copy
import threading
from collections import OrderedDict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .model import RobotModel
from .parameters import BaseParameterization, PaperParameterization

__all__ = ["RobotCache", "process_robot_cache"]


class RobotCache:
    """Robot models and base parameterizations, least recently used first out.

    * Robot models are keyed by the URDF file (resolved path, size, modification time), the
      tool frame, the task axes and gravity; each use gets its own :meth:`RobotModel.copy`.
    * Base (and the paper's) parameterizations are keyed by the URDF text, the tool frame, the task axes, gravity
      and the standard parameters (a payload, locked joints or another URDF get their own);
      each use gets a shallow copy bound to the robot it is built for.

    Args:
        limit: Entries kept per table.
    """

    def __init__(self, limit: int = 256) -> None:
        self.limit = int(limit)
        self._robots: OrderedDict[tuple, RobotModel] = OrderedDict()
        self._params: OrderedDict[tuple, BaseParameterization] = OrderedDict()
        self._lock = threading.Lock()
        self._stats = {"robot_hits": 0, "robot_misses": 0, "param_hits": 0, "param_misses": 0}

    def _get(self, table: OrderedDict, key: tuple, counter: str) -> Any:
        with self._lock:
            found = table.get(key)
            if found is not None:
                table.move_to_end(key)
            self._stats[counter + ("_hits" if found is not None else "_misses")] += 1
            return found

    def _put(self, table: OrderedDict, key: tuple, value: Any) -> None:
        with self._lock:
            table[key] = value
            table.move_to_end(key)
            while len(table) > self.limit:
                table.popitem(last=False)

    def from_urdf(
        self,
        path: str | Path,
        tool_frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] = (0.0, -9.81, 0.0),
    ) -> RobotModel:
        """:meth:`RobotModel.from_urdf`, loaded once per file and settings; an own copy.

        Raises:
            URDFError, FrameNotFound: As :meth:`RobotModel.from_urdf` (never cached).
        """
        p = Path(path)
        try:
            st = p.resolve().stat()
        except OSError:  # let the real constructor report the missing file
            return RobotModel.from_urdf(path, tool_frame, task_axes, gravity)
        key = (
            str(p.resolve()),
            st.st_size,
            st.st_mtime_ns,
            tool_frame,
            tuple(task_axes),
            tuple(float(g) for g in gravity),
        )
        robot = self._get(self._robots, key, "robot")
        if robot is None:
            robot = RobotModel.from_urdf(path, tool_frame, task_axes, gravity)
            self._put(self._robots, key, robot)
        return robot.copy()

    def base_parameterization(self, robot: RobotModel) -> BaseParameterization:
        """``BaseParameterization(robot)``, identified once per robot model; bound to ``robot``."""
        return self._parameterization(BaseParameterization, robot)

    def paper_parameterization(self, robot: RobotModel) -> PaperParameterization:
        """``PaperParameterization(robot)`` (the paper's five parameters of a planar 2R arm),
        its maps made once per robot model; bound to ``robot``.

        Raises:
            ParameterizationError: As ``PaperParameterization(robot)`` (never cached).
        """
        return self._parameterization(PaperParameterization, robot)

    def _parameterization(self, kind: type, robot: RobotModel) -> Any:
        key = (
            kind.__name__,
            robot.urdf_xml,
            robot.tool_frame,
            tuple(robot.task_axes),
            tuple(float(g) for g in robot.gravity),
            robot.standard_parameters().tobytes(),
        )
        found = self._get(self._params, key, "param")
        if found is None:
            found = kind(robot)
            self._put(self._params, key, found)
        bound = copy.copy(found)
        bound.robot = robot
        return bound

    def stats(self) -> dict[str, int]:
        """Hits and misses so far."""
        with self._lock:
            return dict(self._stats)


_PROCESS_CACHE = RobotCache()


def process_robot_cache() -> RobotCache:
    """This process's :class:`RobotCache`, used by :func:`~impedance_lab.runner.run_config`
    and by a sweep's or tune's cells: a loop of runs, a sweep worker or a tune worker builds
    each robot (and the IAC's base parameters) once. Entries are keyed by the URDF file's
    path, size and modification time, so an edited file is loaded again."""
    return _PROCESS_CACHE

"""Per-worker caches of what a trial cell would otherwise rebuild every time.

A worker runs thousands of cells that differ only in a few gains. Validating a config and
loading its robot (parsing the URDF, building Pinocchio's model, identifying the IAC's base
parameters by QR over random states) cost several times the run itself on small arms, so each
worker process keeps:

* validated configs, keyed by the hash of their raw mapping;
* robot models, keyed by the URDF file (resolved path, size, modification time), the tool
  frame, the task axes and gravity; each use gets its own :meth:`RobotModel.copy`;
* base parameterizations, keyed by the URDF text, the tool frame, the task axes, gravity and
  the standard parameters (so a payload or another URDF gets its own); each use gets a shallow
  copy bound to the robot it is built for.

The caches are installed only inside :func:`worker_caches` (a trial cell), so nothing else in
the package sees them.
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import json
from collections import OrderedDict
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["cache_stats", "cached_config", "worker_caches"]

_LIMIT = 256
_configs: OrderedDict[str, Any] = OrderedDict()
_robots: OrderedDict[tuple, Any] = OrderedDict()
_params: OrderedDict[tuple, Any] = OrderedDict()
_stats = {"config_hits": 0, "config_misses": 0, "robot_hits": 0, "robot_misses": 0}


def _remember(cache: OrderedDict, key: Any, value: Any) -> None:
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > _LIMIT:
        cache.popitem(last=False)


def raw_hash(raw: dict) -> str:
    """The hash of a raw config mapping (its identity in the config cache)."""
    text = json.dumps(raw, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def cached_config(raw: dict, source: str):
    """``validate_config(raw, source)``, once per distinct mapping in this process."""
    from ..config import validate_config

    key = raw_hash(raw) + "\0" + source
    cfg = _configs.get(key)
    if cfg is None:
        _stats["config_misses"] += 1
        cfg = validate_config(raw, source)
        _remember(_configs, key, cfg)
    else:
        _stats["config_hits"] += 1
        _configs.move_to_end(key)
    return cfg


def cache_stats() -> dict[str, int]:
    """Hits and misses of this process's caches so far."""
    return dict(_stats)


@contextlib.contextmanager
def worker_caches() -> Iterator[None]:
    """Within the block, robot models and base parameterizations come from this process's
    caches (the classes' own constructors are restored afterwards)."""
    from ..controllers import iac
    from ..robot.model import RobotModel

    original_from_urdf = RobotModel.__dict__["from_urdf"]
    original_base = iac.BaseParameterization

    def from_urdf(cls, path, tool_frame, task_axes=("x", "y"), gravity=(0.0, -9.81, 0.0)):
        p = Path(path)
        try:
            st = p.resolve().stat()
            key: tuple | None = (
                str(p.resolve()),
                st.st_size,
                st.st_mtime_ns,
                tool_frame,
                tuple(task_axes),
                tuple(float(g) for g in gravity),
            )
        except OSError:
            key = None  # let the real constructor report the missing file
        if key is None:
            return original_from_urdf.__func__(cls, path, tool_frame, task_axes, gravity)
        robot = _robots.get(key)
        if robot is None:
            _stats["robot_misses"] += 1
            robot = original_from_urdf.__func__(cls, path, tool_frame, task_axes, gravity)
            _remember(_robots, key, robot)
        else:
            _stats["robot_hits"] += 1
        return robot.copy()

    def base_parameterization(robot, *args, **kwargs):
        key = (
            robot.urdf_xml,
            robot.tool_frame,
            tuple(robot.task_axes),
            tuple(float(g) for g in robot.gravity),
            robot.standard_parameters().tobytes(),
            repr(args),
            repr(sorted(kwargs.items())),
        )
        found = _params.get(key)
        if found is None:
            found = original_base(robot, *args, **kwargs)
            _remember(_params, key, found)
        bound = copy.copy(found)
        bound.robot = robot
        return bound

    RobotModel.from_urdf = classmethod(from_urdf)  # type: ignore[method-assign,assignment]
    iac.BaseParameterization = base_parameterization  # type: ignore[misc,assignment]
    try:
        yield
    finally:
        RobotModel.from_urdf = original_from_urdf  # type: ignore[method-assign]
        iac.BaseParameterization = original_base  # type: ignore[misc]

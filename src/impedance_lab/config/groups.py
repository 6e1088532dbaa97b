"""Cells built once per group: a sweep's or a tune's cells that differ only in numbers.

Most cells of a sweep or a tune differ from one another only in a few gains. Building each
whole (loading its robots, identifying the IAC's base parameters, tabulating its trajectories,
compiling its robot models) costs as much as its compiled loop. :func:`build_cell` groups the
cells of a worker by structure: two cells are in one group when their raw configs are equal in
every section but ``name``, ``controller`` and ``impedance`` (the same robot, environment,
task, simulation and initial state, so the same sizes and kinds there) and have the same
controller kind, from the same source,
under the same plug-in registries, with their URDF files unchanged on disk. A group's first
cell is built whole (:func:`~impedance_lab.config.build.assemble`); every later cell shares its
robots, base parameters, wall, sensor, actuator, trajectories and plant, and builds only its
own outer loop and controller from its validated sections
(:func:`~impedance_lab.config.build.rebuild_numbers`), exactly as the whole build does. The
experiments of a group also share a compile cache (the robots' model specs, the
tabulated trajectories and K_e(t), the limits: values the compiled loop copies; and each
robot compiled once, which every cell gets a copy of, ``Robot.copy()``), so each cell's
compiled parts are still its own objects.

A cell whose numbers make a problem (a gain of the wrong length), a cell whose config asks for
the Python engine or runs longer than :data:`MAX_STEPS`, and any cell built without a robot
cache are built whole, as today; a grouped cell that the compiled engine cannot take after all
is built whole before the Python loop runs it (``Experiment.whole``; its group is dropped):
every cell's result equals its single ``run_config`` run bit for bit (``tests/test_batch.py``). Each thread keeps its own groups (least recently used first out).
"""

from __future__ import annotations

import json
import os
import threading
from collections import OrderedDict
from typing import Any

from .build import assemble, rebuild_numbers

__all__ = ["build_cell", "group_stats"]

#: Groups kept per thread.
LIMIT = 16
#: Longest run kept as a group [control periods]: a group holds its trajectories' tables, and
#: a longer run's build is small beside its loop anyway.
MAX_STEPS = 20_000
#: The sections a cell of a group may change (rebuilt for every cell).
NUMBERS = ("name", "controller", "impedance")

_local = threading.local()
_stats_lock = threading.Lock()
_stats = {"group_hits": 0, "group_misses": 0, "whole": 0}


def _count(what: str) -> None:
    with _stats_lock:
        _stats[what] += 1


def group_stats() -> dict[str, int]:
    """Cells built from a group (hits), groups built (misses) and cells built whole in this
    process so far."""
    with _stats_lock:
        return dict(_stats)


class _Recording:
    """A robot cache that notes the URDF files it loads (to tell when one changes on disk)."""

    def __init__(self, cache: Any) -> None:
        self._cache = cache
        self.files: list[str] = []

    def from_urdf(self, path, *args, **kwargs):
        self.files.append(str(path))
        return self._cache.from_urdf(path, *args, **kwargs)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._cache, name)


def _signature(files: list[str]) -> tuple:
    """Each file's resolved path, size and modification time (None for a missing file)."""
    out: list[tuple[str, int | None, int | None]] = []
    for f in files:
        try:
            st = os.stat(os.path.realpath(f))  # Path(f).resolve().stat(), without the objects
            out.append((f, st.st_size, st.st_mtime_ns))
        except OSError:
            out.append((f, None, None))
    return tuple(out)


class _Group:
    """A group's first experiment, what its cells rebuild from, and their compile cache."""

    def __init__(self, exp: Any, numbers: Any, files: list[str]) -> None:
        self.exp, self.numbers, self.files = exp, numbers, files
        self.signature = _signature(files)
        self.compile_cache: dict = {}
        exp.compile_cache = self.compile_cache

    def fresh(self) -> bool:
        """The group's URDF files are as they were when it was built."""
        return _signature(self.files) == self.signature

    def cell(self, cfg: Any) -> Any:
        """The experiment of ``cfg`` (a cell of this group), or None: build it whole."""
        exp = rebuild_numbers(self.exp, self.numbers, cfg)
        if exp is None:
            return None
        exp.compile_cache = self.compile_cache
        return exp


def _groups() -> OrderedDict:
    groups = getattr(_local, "groups", None)
    if groups is None:
        groups = _local.groups = OrderedDict()
    return groups


def _key(raw: dict, source: str | None) -> str:
    from ..plugins import schema_version

    rest = {k: v for k, v in raw.items() if k not in NUMBERS}
    controller = raw.get("controller")
    rest["controller kind"] = controller.get("kind") if isinstance(controller, dict) else None
    text = json.dumps(rest, sort_keys=True, default=str, separators=(",", ":"))
    return f"{schema_version()}\0{source}\0{os.getcwd()}\0{text}"


def _whole(key: str, cfg: Any, source: str | None, robot_cache: Any) -> Any:
    """A group's cell built whole, for the Python loop (the compiled engine cannot run it):
    the group is dropped, so its later cells are built whole at once."""
    from .build import build_experiment

    _groups().pop(key, None)
    return build_experiment(cfg, source, robot_cache=robot_cache)


def build_cell(cfg: Any, source: str | None, robot_cache: Any, raw: Any) -> Any:
    """The :class:`~impedance_lab.simulation.Experiment` of a validated cell config, equal to
    ``build_experiment(cfg, source, robot_cache=robot_cache)``, built from its group's first
    experiment when it has one (see the module's text).

    Args:
        cfg: The cell's validated config.
        source: Its config file (for messages and relative paths).
        robot_cache: The worker's :class:`~impedance_lab.robot.cache.RobotCache` (None: the
            cell is built whole, nothing cached).
        raw: The raw mapping ``cfg`` was validated from (its group is found by it).

    Raises:
        ConfigError, URDFError, FrameNotFound, RobotNotFound: As ``build_experiment``.
    """
    from .build import build_experiment

    if robot_cache is None or not isinstance(raw, dict):
        _count("whole")
        return build_experiment(cfg, source, robot_cache=robot_cache)
    key, groups = _key(raw, source), _groups()
    group = groups.get(key)
    if group is not None and group.fresh():
        groups.move_to_end(key)
        exp = group.cell(cfg)
        if exp is not None:
            _count("group_hits")
            exp.whole = lambda: _whole(key, cfg, source, robot_cache)
            return exp
        _count("whole")
        return build_experiment(cfg, source, robot_cache=robot_cache)
    recording = _Recording(robot_cache)
    exp, numbers = assemble(cfg, source, recording)
    _count("group_misses")
    if exp.engine == "compiled" and exp.steps <= MAX_STEPS:
        groups[key] = _Group(exp, numbers, recording.files)
        while len(groups) > LIMIT:
            groups.popitem(last=False)
    else:
        groups.pop(key, None)
    return exp

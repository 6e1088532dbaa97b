"""Per-worker caches of what a trial cell would otherwise rebuild every time.

A worker runs thousands of cells that differ only in a few gains. Validating a config and
loading its robot (parsing the URDF, building Pinocchio's model, identifying the IAC's base
parameters by QR over random states) cost several times the run itself on small arms, so each
worker process keeps:

* validated configs, keyed by the hash of their raw mapping and the config's source;
* the process's :class:`~impedance_lab.robot.cache.RobotCache` (robot models and base
  parameterizations), handed explicitly to
  :func:`~impedance_lab.config.build_experiment` by the trial cell.

Nothing is patched: the caches are guarded by locks, so a worker running several cells at
once (``--nthreads`` > 1) builds each with its own robots.
"""

from __future__ import annotations

import hashlib
import json
import threading
from collections import OrderedDict
from typing import Any

from ..robot.cache import RobotCache, process_robot_cache

__all__ = ["cache_stats", "cached_config", "worker_robot_cache"]

_LIMIT = 256
_configs: OrderedDict[str, Any] = OrderedDict()
_lock = threading.Lock()
_stats = {"config_hits": 0, "config_misses": 0}
_robot_cache = process_robot_cache()  # shared with run_config and a sweep's cells


def raw_hash(raw: dict) -> str:
    """The hash of a raw config mapping (its identity in the config cache)."""
    text = json.dumps(raw, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def cached_config(raw: dict, source: str):
    """``validate_config(raw, source)``, once per distinct mapping in this process."""
    from ..config import validate_config

    key = raw_hash(raw) + "\0" + source
    with _lock:
        cfg = _configs.get(key)
        _stats["config_hits" if cfg is not None else "config_misses"] += 1
        if cfg is not None:
            _configs.move_to_end(key)
    if cfg is None:
        cfg = validate_config(raw, source)
        with _lock:
            _configs[key] = cfg
            while len(_configs) > _LIMIT:
                _configs.popitem(last=False)
    return cfg


def worker_robot_cache() -> RobotCache:
    """This process's robot cache, for :func:`~impedance_lab.config.build_experiment`."""
    return _robot_cache


def cache_stats() -> dict[str, int]:
    """Hits and misses of this process's caches so far (configs, robots, base parameters)."""
    with _lock:
        stats = dict(_stats)
    return stats | _robot_cache.stats()

"""A sweep's cells composed from their base config: each base config is validated (and built)
once, each swept value once against it, and a cell is the base's resolved config with those
values' differences (validated whole when two values change a common part); repeats reseed
every seeded stage.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..config.groups import build_cell
from ..config.loading import apply_overrides, validate_config
from ..exceptions import ImpedanceLabError
from ..robot.cache import process_robot_cache

__all__: list[str] = []


def _ident(value: Any) -> str:
    return json.dumps(value, sort_keys=True, default=str)


def _diff(base: Any, new: Any, path: tuple = ()) -> list[tuple[tuple, Any]]:
    """The leaves (paths into nested mappings) where ``new`` differs from ``base``; a mapping
    whose keys differ, a list or a scalar is one leaf."""
    if isinstance(base, dict) and isinstance(new, dict) and base.keys() == new.keys():
        out: list[tuple[tuple, Any]] = []
        for k in new:
            out.extend(_diff(base[k], new[k], (*path, k)))
        return out
    return [] if base == new else [(path, new)]


def _overlap(a: tuple, b: tuple) -> bool:
    n = min(len(a), len(b))
    return a[:n] == b[:n]


def _put(tree: dict, path: tuple, value: Any) -> dict:
    """``tree`` with ``value`` at ``path``: the mappings along the path are copied, the rest is
    shared (so a cell costs a few dict copies, not a deep copy)."""
    if not path:
        return value
    out = dict(tree)
    out[path[0]] = _put(tree[path[0]], path[1:], value) if len(path) > 1 else value
    return out


def _reseed(tree: Any, offset: int) -> tuple[Any, int]:
    """``tree`` with every integer ``seed`` (of every seeded stage: sensor, sensor faults,
    actuator faults, plug-ins) offset by ``offset``; and how many seeds there were."""
    if isinstance(tree, dict):
        out, n = {}, 0
        for k, v in tree.items():
            if k == "seed" and isinstance(v, int) and not isinstance(v, bool):
                out[k], n = v + offset, n + 1
            else:
                out[k], m = _reseed(v, offset)
                n += m
        return out, n
    if isinstance(tree, list):
        items = [_reseed(v, offset) for v in tree]
        return [v for v, _ in items], sum(m for _, m in items)
    return tree, 0


class _Base:
    """One base config of a sweep, validated (and built) once; each swept key's value is then
    validated once against it, and a cell is the base with those values' differences."""

    def __init__(self, config: str, base: dict, path: Path, cwd: Path, check: bool) -> None:
        self.config, self.base, self.path, self.cwd, self.check = config, base, path, cwd, check
        self.dump = self._resolve(base)
        self.diffs: dict[str, list[tuple[tuple, Any]] | None] = {}
        self.verbatim: set[str] = set()

    def bounds(self, key: str, low: float, high: float) -> None:
        """Validate a random key at its two bounds; when both are stored as given (a plain
        number field, whose constraints are an interval), the samples between them are used
        without validating each one."""
        path = tuple(key.split("."))
        for value in (low, high):
            node: Any = self.cell({key: value})
            for part in path:
                node = node.get(part) if isinstance(node, dict) else None
            others = [p for p, _ in self.diffs[_ident({key: value})] or [] if p != path]
            if isinstance(node, bool) or not isinstance(node, (int, float)) or node != value:
                return
            if others:
                return
        self.verbatim.add(key)

    def _resolve(self, raw: dict) -> dict:
        cfg = validate_config(raw, str(self.path))
        if self.check:  # built as a worker builds it: from its group (build_cell), each robot
            build_cell(cfg, str(self.path), process_robot_cache(), raw)  # loaded once
        return cfg.model_dump(mode="json")

    def full(self, values: dict[str, Any]) -> dict:
        """Validate (and build) the whole cell: the slow path, for keys that interact."""
        items = [f"{k}={json.dumps(v)}" for k, v in values.items()]
        return self._resolve(apply_overrides(self.base, items, cwd=self.cwd))

    def cell(self, values: dict[str, Any], units: list[dict[str, Any]] | None = None) -> dict:
        """The resolved config of the base with ``values``, composed from ``units`` (groups of
        keys validated together: each grid key alone, a zip row as a whole; default one key
        each). A unit that fails alone, or units that change a common part, fall back to
        validating the whole cell."""
        changes: list[tuple[tuple, Any]] = []
        for unit in units if units is not None else [{k: v} for k, v in values.items()]:
            if len(unit) == 1 and next(iter(unit)) in self.verbatim:
                key, value = next(iter(unit.items()))
                diff: list[tuple[tuple, Any]] | None = [(tuple(key.split(".")), value)]
            else:
                ident = _ident(unit)
                if ident not in self.diffs:
                    try:
                        self.diffs[ident] = _diff(self.dump, self.full(unit))
                    except ImpedanceLabError:
                        self.diffs[ident] = None  # maybe valid with the other keys' values
                diff = self.diffs[ident]
            if diff is None:
                return self.full(values)
            for p, _ in diff:
                if any(_overlap(p, q) for q, _ in changes):
                    return self.full(values)  # two keys change one part: validate together
            changes.extend(diff)
        tree = self.dump
        for p, v in changes:
            tree = _put(tree, p, v)
        return tree

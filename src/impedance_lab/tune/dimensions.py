"""A tune's Optuna parameters, resolved against its base config: each ``params`` key found
and shaped (:func:`param_dimensions`), each ``loops`` entry's gains found
(:func:`loop_dimensions`), and every parameter's start, the config's own value
(:func:`start_values`).

``fail(key, message)`` returns the exception to raise (one line naming the dotted key).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ..config.errors import short_repr
from .bandwidth import TRANSFORMS
from .loops import loop_start
from .schema import ParamSpec, TuneSpec
from .setup import Dimension, TuneSetup

__all__ = ["lookup", "loop_dimensions", "param_dimensions", "start_values"]

#: ``fail(key, message)``: the exception to raise.
Fail = Callable[[str, str], Exception]


def param_dimensions(spec: TuneSpec, resolved: dict, fail: Fail) -> list[Dimension]:
    """The Optuna parameters of ``spec.params``, each range checked and each key found in the
    resolved base config: a scalar is one dimension, a vector one (``axes: tied``) or one per
    axis (``axes: per_axis``)."""
    dims: list[Dimension] = []
    for key, p in spec.params.items():
        at = f"params.{key}"
        if not p.low < p.high:
            raise fail(at, f"needs low < high (got low {p.low:g}, high {p.high:g})")
        if p.log and not p.low > 0:
            raise fail(at, f"log: true needs 0 < low (got low {p.low:g})")
        if p.integer and math.floor(p.high) < math.ceil(p.low):
            raise fail(at, "int: true needs an integer between low and high")
        found, value, valid = lookup(resolved, key)
        if not found:
            raise fail(
                at,
                f"{key} is not a key of config {spec.config}"
                + (f"; valid keys there: {', '.join(valid)}" if valid else ""),
            )
        dims += _dimensions_of(key, p, value, at, fail)
    return dims


def _dimensions_of(key: str, p: ParamSpec, value: Any, at: str, fail: Fail) -> list[Dimension]:
    """One gain's dimensions, by the shape of its value in the config."""
    if isinstance(value, list):
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            raise fail(at, f"{key} is not a number or a vector of numbers")
        if p.axes is None:
            raise fail(
                f"{at}.axes",
                f"{key} is a vector of {len(value)}: give axes: tied or axes: per_axis",
            )
        if p.axes == "tied":
            return [Dimension(key, key, None, len(value), p)]
        return [Dimension(f"{key}[{i}]", key, i, len(value), p) for i in range(len(value))]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if p.axes == "per_axis":
            raise fail(f"{at}.axes", f"{key} is a scalar: per_axis needs a vector")
        return [Dimension(key, key, None, None, p)]
    raise fail(at, f"{key} is {short_repr(value)}, not a number to tune")


def loop_dimensions(spec: TuneSpec, resolved: dict, raw_keys: set[str], fail: Fail):
    """The Optuna parameters of ``spec.loops`` and the base values of the gains they set.

    Returns:
        (dimensions, loop_values): ``loops.<name>.omega`` (and ``.zeta``), log-uniform; each
        gain key a transform sets -> the resolved config's value.
    """
    dims: list = []
    values: dict = {}
    owner: dict[tuple[str, int | None], str] = {}
    kind = resolved.get("controller", {}).get("kind")
    for name, loop in spec.loops.items():
        at = f"loops.{name}"
        t = TRANSFORMS[loop.transform]
        if kind not in t.kinds:
            raise fail(
                f"{at}.transform",
                f"{t.name} is a transform of {', '.join(t.kinds)}, not of controller.kind {kind}",
            )
        for key, axis in t.targets:
            found, value, _ = lookup(resolved, key)
            if not found:
                raise fail(
                    f"{at}.transform", f"{t.name} sets {key}, which config {spec.config} lacks"
                )
            if key in raw_keys:
                raise fail(f"{at}.transform", f"{t.name} sets {key}, which params also tunes")
            if (
                (key, axis) in owner
                or (key, None) in owner
                or (axis is None and any(k == key for k, _ in owner))
            ):
                raise fail(
                    f"{at}.transform", f"{key} is set by loops.{owner.get((key, axis), '?')} too"
                )
            if axis is not None and not (isinstance(value, list) and axis < len(value)):
                raise fail(f"{at}.transform", f"{t.name} sets {key}[{axis}]: not a vector there")
            owner[(key, axis)] = name
            values[key] = value
        dims.append(
            Dimension(f"{at}.omega", f"{at}.omega", None, None,
                      ParamSpec.model_validate({"low": loop.omega.low, "high": loop.omega.high, "log": True}))
        )  # fmt: skip
        if loop.zeta is not None:
            dims.append(
                Dimension(f"{at}.zeta", f"{at}.zeta", None, None,
                          ParamSpec.model_validate({"low": loop.zeta.low, "high": loop.zeta.high, "log": True}))
            )  # fmt: skip
    return dims, values


def start_values(setup_: TuneSetup, resolved: dict) -> dict[str, float]:
    """The config's own value of every dimension (a loop's: the inverse of its transform)."""
    out = {d.name: _start(d, resolved) for d in setup_.dimensions if not d.key.startswith("loops.")}
    return out | loop_start(setup_.spec.loops, setup_.loop_values)


def _start(d: Dimension, resolved: dict) -> float:
    """The config's own value of a dimension (for the scenario checks)."""
    _, value, _ = lookup(resolved, d.key)
    if isinstance(value, list):
        value = value[d.axis if d.axis is not None else 0]
    return float(value)


def lookup(tree: Any, key: str) -> tuple[bool, Any, list[str]]:
    """(found, value, valid keys at the level where the lookup stopped)."""
    node = tree
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return False, None, sorted(node) if isinstance(node, dict) else []
        node = node[part]
    return True, node, []

"""A tune file's ``loops`` block: each loop a bandwidth ω [rad/s] and a damping ratio ζ [-]
mapped to a controller's gains by a transform of :mod:`.bandwidth`.

Checked as written (:func:`check_loops_raw`), then against the config
(:func:`~.dimensions.loop_dimensions`); a trial's gains are the transform of its (ω, ζ)
(:func:`loop_overrides`), and a loop starts at the inverse of the config's own gains
(:func:`loop_start`).
"""

from __future__ import annotations

import json
import math
from typing import Any

from .bandwidth import TRANSFORMS, gains, inverse
from .schema import LoopSpec

__all__ = ["check_loops_raw", "loop_overrides", "loop_start"]


def check_loops_raw(loops, fail) -> None:
    """A tune file's ``loops`` block as written, each entry alone (so its own key is named):
    a known transform, ω > 0 and ζ > 0 bounds, ζ given exactly when the transform has one.

    ``fail(key, message)`` returns the exception to raise.
    """
    if loops is None:
        return
    if not isinstance(loops, dict):
        raise fail("loops", "expected a mapping: loop name -> {transform, omega, zeta}")
    for name, entry in loops.items():
        at = f"loops.{name}"
        if not isinstance(entry, dict):
            raise fail(at, "expected a mapping {transform, omega, zeta}")
        for k in entry:
            if k not in ("transform", "omega", "zeta"):
                raise fail(f"{at}.{k}", "unknown key; one of transform, omega, zeta")
        t = entry.get("transform")
        if t not in TRANSFORMS:
            raise fail(
                f"{at}.transform",
                f"unknown transform {t!r}; one of {', '.join(TRANSFORMS)}",
            )
        for q, what in (("omega", "a bandwidth [rad/s]"), ("zeta", "a damping ratio [-]")):
            r = entry.get(q)
            if r is None:
                if q == "omega":
                    raise fail(f"{at}.omega", "missing: {low, high}, " + what)
                if TRANSFORMS[t].uses_zeta:
                    raise fail(f"{at}.zeta", f"missing: transform {t} has a damping ratio")
                continue
            if q == "zeta" and not TRANSFORMS[t].uses_zeta:
                raise fail(f"{at}.zeta", f"transform {t} has no damping ratio (only omega)")
            if not isinstance(r, dict) or set(r) - {"low", "high"} or len(r) != 2:
                raise fail(f"{at}.{q}", "expected {low, high}")
            for b in ("low", "high"):
                v = r[b]
                number = isinstance(v, (int, float)) and not isinstance(v, bool)
                if not number or not math.isfinite(v) or not v > 0:
                    raise fail(f"{at}.{q}.{b}", f"must be a finite number > 0, {what} (got {v!r})")
            if not r["low"] < r["high"]:
                raise fail(
                    f"{at}.{q}", f"needs low < high (got low {r['low']:g}, high {r['high']:g})"
                )


def loop_overrides(
    loops: dict[str, LoopSpec], loop_values: dict, values: dict[str, float]
) -> list[str]:
    """The ``KEY=VALUE`` overrides of the loops' gains at one trial's (ω, ζ) values
    (``loop_values``: each gain's base value, a vector's other axes kept)."""
    out: dict[str, Any] = {}
    for name, loop in loops.items():
        omega = values[f"loops.{name}.omega"]
        zeta = values.get(f"loops.{name}.zeta", 1.0)
        for (key, axis), v in gains(loop.transform, omega, zeta).items():
            base = loop_values[key]
            if axis is None:
                out[key] = [float(v)] * len(base) if isinstance(base, list) else float(v)
            else:
                vec = list(out.get(key, base))
                vec[axis] = float(v)
                out[key] = vec
    return [f"{k}={json.dumps(v)}" for k, v in out.items()]


def loop_start(loops: dict[str, LoopSpec], loop_values: dict) -> dict[str, float]:
    """Each loop's (ω, ζ) at the base config's gains (the inverse transform)."""
    out = {}
    for name, loop in loops.items():
        t = TRANSFORMS[loop.transform]
        vals = {}
        for key, axis in t.targets:
            v = loop_values[key]
            vals[(key, axis)] = v[axis if axis is not None else 0] if isinstance(v, list) else v
        w, z = inverse(loop.transform, vals)
        out[f"loops.{name}.omega"] = w
        if loop.zeta is not None:
            out[f"loops.{name}.zeta"] = z
    return out

"""A study's fingerprint: what makes it one experiment, and the first key at which two differ.

The fingerprint is the resolved base config (its package data paths written as
``<package data>``), the tune spec (params, loops, scenarios, objective, constraints, sampler
with the seed in force) and the versions of impedance_lab and Optuna. It is stored in
``study.db`` when the study is created; a resume whose fingerprint differs is refused naming
the first key that changed (:func:`difference`).
"""

from __future__ import annotations

import json
from typing import Any

from .setup import TuneSetup

__all__ = ["difference", "fingerprint"]


def _short(value: Any) -> str:
    text = json.dumps(value, default=str)
    return text if len(text) <= 60 else text[:57] + "..."


def _json(data: Any) -> Any:
    return json.loads(json.dumps(data, default=str))


def fingerprint(setup: TuneSetup, seed: int) -> dict:
    """The study's fingerprint: resolved base config, tune spec, seed and versions."""
    import optuna

    from .. import __version__
    from ..resources import data_root
    from ..sweep.engine import _translate

    resolved = _translate(_resolved(setup), (str(data_root()), "<package data>"))
    spec = setup.spec.model_dump(mode="json", by_alias=True)
    spec["sampler"]["seed"] = seed
    tune = {k: spec[k] for k in ("params", "scenarios", "objective", "constraints", "sampler")}
    if spec.get("loops"):  # a bandwidth space (absent: the fingerprint of raw gains, as before)
        tune["loops"] = spec["loops"]
    return _json(
        {
            "config": resolved,
            "tune": tune,
            "impedance_lab": __version__,
            "optuna": optuna.__version__,
        }
    )


def _resolved(setup: TuneSetup) -> dict:
    """The base config as validated at load (a TuneSetup made by hand, without it: validated
    now)."""
    if setup.resolved:
        return setup.resolved
    from ..config import validate_config

    return validate_config(setup.base, str(setup.config_path)).model_dump(mode="json")


def difference(old: Any, new: Any, where: str = "") -> tuple[str, str] | None:
    """The first dotted key at which ``old`` and ``new`` differ, and both values (or None)."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in [*old, *(k for k in new if k not in old)]:
            sub = f"{where}.{key}" if where else str(key)
            if key not in new:
                return sub, f"{_short(old[key])} there, absent now"
            if key not in old:
                return sub, f"absent there, {_short(new[key])} now"
            found = difference(old[key], new[key], sub)
            if found:
                return found
        return None
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            found = difference(a, b, f"{where}[{i}]")
            if found:
                return found
        return None
    if old == new:
        return None
    return where or "(top level)", f"{_short(old)} there, {_short(new)} now"

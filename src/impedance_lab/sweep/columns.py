"""The columns of a sweep's results table as the plots read them: the table loaded, each
column's unit and label, numbers and list values, and ``--where`` matching.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import SweepError

__all__ = ["json_key", "unit_of"]


def json_key(value: Any) -> str:
    """A hashable identity of a table value."""
    import json

    return json.dumps(value, sort_keys=True, default=str)


def _load(out: Path) -> list[dict]:
    import pyarrow.parquet as pq

    path = out / "results.parquet"
    if not path.is_file():
        raise SweepError(f"{out} has no results.parquet (run 'impedance-lab sweep' into it first)")
    try:
        return pq.read_table(path).to_pylist()
    except Exception as exc:
        raise SweepError(f"{path} cannot be read: {exc}") from None


def _spans_decades(values: list[float]) -> bool:
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    return bool(v) and min(v) > 0 and max(v) / min(v) > 10


def _ordered(values: list[Any]) -> list[Any]:
    unique = list(dict.fromkeys(values))
    try:
        return sorted(unique)
    except TypeError:
        return unique


_AGG: dict[str, Callable[[list[float]], Any]] = {"mean": np.mean, "max": np.max, "min": np.min}
_FIXED_UNITS = {"t_end": "s", "wall_s": "s", "repeat": "-", "cell": "-"}


def unit_of(column: str) -> str | None:
    """The unit of a results column (a metric, or a swept dotted config key), from the
    docstrings and field descriptions ("[s]"), or None when it has none."""
    import re

    from ..metrics import Metrics

    if column in _FIXED_UNITS:
        return _FIXED_UNITS[column]
    doc = Metrics.__doc__ or ""
    m = re.search(rf"^\s*{re.escape(column)}:(.*?)(?=^\s*\w+:|\Z)", doc, re.S | re.M)
    if m:
        found = re.findall(r"\[([^\]]+)\]", m.group(1))
        return found[-1] if found else "-"
    return _config_unit(column)


def _config_unit(dotted: str) -> str | None:
    import re

    from pydantic import BaseModel

    from ..config.schema import experiment_model
    from ..plugins import LIST_REGISTRIES, REGISTRIES

    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):  # a plug-in section: the key in any of its kinds
        section = ".".join(parts[:i])
        registry = REGISTRIES.get(section) or LIST_REGISTRIES.get(section)
        if registry is not None and i < len(parts):
            for item in registry.describe():
                for k in item["keys"]:
                    if k["key"] == parts[i]:
                        found = re.findall(r"\[([^\]]+)\]", k["description"])
                        if found:
                            return found[-1]
            return None
    model: Any = experiment_model()
    description = None
    for part in parts:
        fields = getattr(model, "model_fields", None)
        if not fields or part not in fields:
            return None
        field = fields[part]
        description = field.description or ""
        nxt = field.annotation
        for arg in getattr(nxt, "__args__", ()) or ():
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                nxt = arg
        model = nxt if isinstance(nxt, type) and issubclass(nxt, BaseModel) else None
    found = re.findall(r"\[([^\]]+)\]", description or "")
    return found[-1] if found else None


def _label(column: str) -> str:
    unit = unit_of(column)
    return f"{column} [{unit}]" if unit else column


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def _short_list(value: Any) -> str:
    text = json_key(list(value))
    return text if len(text) <= 40 else text[:37] + "..."


def _matches(cell: Any, wanted: str) -> bool:
    """``--where`` equality: numbers as numbers (1 finds 1.0), a list as a YAML list of the
    same length whose items match (``[4000, 4000]``), anything else as text."""
    if isinstance(cell, (list, tuple)):
        import yaml

        try:
            items = yaml.safe_load(wanted)
        except yaml.YAMLError:
            return False
        if not isinstance(items, list) or len(items) != len(cell):
            return False
        return all(_matches(c, json_key(w) if not isinstance(w, str) else w)
                   for c, w in zip(cell, items, strict=True))  # fmt: skip
    number = _number(cell)
    if number is not None:
        try:
            target = float(wanted)
        except ValueError:
            return False
        return math.isclose(number, target, rel_tol=1e-12, abs_tol=0.0) or number == target
    return str(cell) == wanted


def _swept(columns: list[str]) -> list[str]:
    """``config`` and the swept keys: the columns before ``repeat``."""
    return columns[: columns.index("repeat")] if "repeat" in columns else ["config"]

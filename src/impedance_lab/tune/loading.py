"""Reading a tune file: YAML, each entry checked as written (so that its own key is named),
then the whole as a :class:`~.schema.TuneSpec`, then checked against its config, once
(:func:`~.validate.prepare`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..config.errors import format_errors, short_repr
from ..config.yaml_io import read_yaml_text
from .errors import fail
from .loops import check_loops_raw
from .schema import ObjectiveSpec, ParamSpec, TuneSpec
from .search_block import check_search_raw
from .setup import TuneSetup
from .validate import prepare

__all__ = ["load_tune"]


def load_tune(path: str | Path) -> TuneSetup:
    """Read and validate a tune file (a path, or a shipped tune file's name).

    Raises:
        TuneError: One line naming the dotted key and what was expected.
    """
    from ..resources import resolve_tune

    path = resolve_tune(path)
    where = _label(path)
    data = read_yaml_text(path.read_bytes(), where)
    if not isinstance(data, dict):
        raise fail(where, "", "top level must be a mapping")
    _check_raw(data, where)
    try:
        spec = TuneSpec.model_validate(data)
    except ValidationError as exc:
        key, msg = format_errors(exc, TuneSpec)[0]
        raise fail(where, key, msg) from None
    return prepare(spec, path.parent, where, path)


def _check_raw(data: dict, where: str) -> None:
    """The entries whose own keys a whole-file validation would not name: each of ``params``,
    ``loops``, ``search.widen``, each objective and each ``constraints.max`` bound."""
    params = data.get("params")
    for key, bounds in params.items() if isinstance(params, dict) else ():
        try:  # each entry alone, so that its own keys are named (params.K1.hi)
            ParamSpec.model_validate(bounds)
        except ValidationError as exc:
            problems = sorted(format_errors(exc, ParamSpec), key=lambda p: "unknown" not in p[1])
            sub, msg = problems[0]
            raise fail(where, f"params.{key}" + (f".{sub}" if sub else ""), msg) from None
    check_loops_raw(data.get("loops"), lambda k, m: fail(where, k, m))
    check_search_raw(data.get("search"), lambda k, m: fail(where, k, m))
    objective = data.get("objective")
    entries = (
        [(f"objective[{i}]", o) for i, o in enumerate(objective)]
        if isinstance(objective, list)
        else [("objective", objective)]
    )
    for at, entry in entries if objective is not None else ():
        _check_objective_raw(entry, at, where)
    constraints = data.get("constraints")
    for side, what in (("max", "largest"), ("min", "least")):
        bounds = constraints.get(side) if isinstance(constraints, dict) else None
        for name, bound in bounds.items() if isinstance(bounds, dict) else ():
            if (
                isinstance(bound, bool)
                or not isinstance(bound, (int, float))
                or not math.isfinite(bound)
            ):
                raise fail(
                    where,
                    f"constraints.{side}.{name}",
                    f"expected a finite number, the {what} value allowed (got {short_repr(bound)})",
                )


def _check_objective_raw(entry: Any, at: str, where: str) -> None:
    """One objective of the file alone, so that its own keys (and each weight) are named."""
    metric = entry.get("metric") if isinstance(entry, dict) else None
    for name, weight in metric.items() if isinstance(metric, dict) else ():
        number = isinstance(weight, (int, float)) and not isinstance(weight, bool)
        if not number or not math.isfinite(weight) or not weight > 0:
            raise fail(
                where,
                f"{at}.metric.{name}",
                f"weight {short_repr(weight)}: a weight must be a finite positive number "
                "(every objective is minimized: 0 would drop the metric, a negative weight "
                "maximize it)",
            )
    try:
        ObjectiveSpec.model_validate(entry)
    except ValidationError as exc:
        problems = sorted(format_errors(exc, ObjectiveSpec), key=lambda p: "unknown" not in p[1])
        sub, msg = problems[0]
        raise fail(where, f"{at}.{sub}" if sub else at, msg) from None


def _label(path: Path) -> str:
    """How messages name a tune file: a shipped one by its name (``tuned_comparison/dac``),
    never by the install's path; any other as given."""
    from ..resources import tunes_dir

    try:
        resolved = path.resolve()
        if resolved.suffix == ".yaml" and resolved.parent.parent == tunes_dir().resolve():
            return f"{resolved.parent.name}/{resolved.stem}"
    except OSError:
        pass
    return str(path)

"""A tune file's ``search`` block (:mod:`.search`), checked: as written
(:func:`check_search_raw`), then against the tune's parameters (:func:`check_search`).

``fail(key, message)`` returns the exception to raise (one line naming the dotted key).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from .schema import TuneSpec

if TYPE_CHECKING:
    from .setup import Dimension

__all__ = ["check_search", "check_search_raw"]

Fail = Callable[[str, str], Exception]


def check_search_raw(search: Any, fail: Fail) -> None:
    """``search.widen``'s entries as written: each a pair [lowest, highest] of numbers."""
    if not isinstance(search, dict):
        return
    widen = search.get("widen")
    if widen is None:
        return
    if not isinstance(widen, dict):
        raise fail("search.widen", "expected a mapping: parameter -> [lowest, highest]")
    for name, cap in widen.items():
        ok = (
            isinstance(cap, list)
            and len(cap) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in cap)
            and all(math.isfinite(v) for v in cap)
        )
        if not ok:
            raise fail(
                f"search.widen.{name}",
                f"expected [lowest, highest], two finite numbers (got {cap!r})",
            )


def check_search(spec: TuneSpec, dims: Sequence[Dimension], fail: Fail) -> None:
    """The ``search`` block against the parameters: the cap holds a step, every widened name is
    a parameter, and every cap contains its parameter's range (a cap inside it is refused)."""
    s = spec.search
    if s is None:
        return
    if s.cap < s.step:
        raise fail("search.cap", f"must be at least search.step ({s.step}; got {s.cap})")
    by_name = {d.name: d for d in dims}
    for name, (lo, hi) in s.widen.items():
        at = f"search.widen.{name}"
        d = by_name.get(name)
        if d is None:
            raise fail(at, f"not a tuned parameter; one of {', '.join(by_name)}")
        if not lo <= d.spec.low or not hi >= d.spec.high:
            raise fail(
                at,
                f"cap [{lo:g}, {hi:g}] is inside the range [{d.spec.low:g}, {d.spec.high:g}]: "
                "a cap must contain the range it widens",
            )
        if d.spec.log and not lo > 0:
            raise fail(at, f"a log parameter's cap needs 0 < lowest (got {lo:g})")
        if d.spec.integer:
            raise fail(at, "an integer parameter is not widened")

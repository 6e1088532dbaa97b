"""What a plug-in concept promises: its hooks and what each returns, declared by its base class.

Every base class of a plug-in concept (the controller, a sensor or actuator stage, the
position, force, stiffness and disturbance profiles, the surfaces) carries a :class:`Contract`
as its class attribute ``contract``: the length of the vectors it works with (a dotted path of
the :class:`~impedance_lab.plugins.BuildContext`, e.g. ``robot.nv``, or a number) and, per
hook, a :class:`Returns`: the words a failure message uses for what the hook must return, and
the check of a returned value. :mod:`impedance_lab.plugin_guard` reads these declarations and
nothing else: a new concept declares its own contract and is guarded with no change there.

A shape is a tuple of dimensions: a number, :data:`SIZE` (the contract's size) or
:data:`TIMES` (the shape of the hook's first argument, the times of a ``sample(times)``).
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "SIZE",
    "TIMES",
    "VECTOR",
    "Contract",
    "Returns",
    "any_value",
    "motion",
    "norms",
    "number",
    "vector",
]

#: A dimension: the contract's size (nv, n or 3).
SIZE = "size"
#: A dimension: the shape of the hook's first argument (``times``).
TIMES = "times"
#: The words for a vector of the contract's size.
VECTOR = "a numpy float array of shape ({size},), finite"

Dim = int | str
#: check(value, size, args) -> "" when fine, else what was got instead.
Check = Callable[[Any, int, tuple], str]


def _shape(dims: tuple[Dim, ...], size: int, args: tuple) -> tuple[int, ...]:
    out: list[int] = []
    for dim in dims:
        if dim == SIZE:
            out.append(size)
        elif dim == TIMES:
            out.extend(np.shape(args[0]) if args else ())
        else:
            out.append(int(dim))
    return tuple(out)


def got(value: Any) -> str:
    """What ``value`` is, in a few words ("None", "an array of shape … and dtype …", "a …")."""
    if value is None:
        return "None"
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    text = repr(value)
    text = text if len(text) <= 60 else text[:57] + "..."
    return f"a {type(value).__name__} {text}"


def vector_problem(value: Any, shape: tuple[int, ...]) -> str:
    """'' when ``value`` is a finite float array of ``shape``, else what it is instead."""
    if not isinstance(value, np.ndarray) or value.shape != shape or value.dtype.kind != "f":
        return f"got {got(value)}"
    # A short vector (every step): one Python sum is finite iff every entry is (a sum that
    # overflowed is looked at again below). A long one (a tabulated profile): numpy.
    if value.ndim == 1 and value.size <= 64 and math.isfinite(sum(value.tolist())):
        return ""
    flat = value.reshape(-1)
    finite = np.isfinite(flat)
    if finite.all():
        return ""
    bad = int(np.argmin(finite))
    return f"got a non-finite value {flat[bad]} at index {bad}"


def number_problem(value: Any) -> str:
    """'' when ``value`` is one finite real number (not a bool), else what it is instead."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return f"got {got(value)}"
    if not math.isfinite(value):
        return f"got {value}"
    return ""


def _norms_problem(value: Any) -> str:
    if not isinstance(value, dict):
        return f"got {got(value)}"
    for name, one in value.items():
        if not isinstance(name, str):
            return f"got the name {name!r}, not a string"
        problem = number_problem(one)
        if problem:
            return f"{name!r}: {problem}"
    return ""


def _motion_problem(value: Any, shape: tuple[int, ...]) -> str:
    parts = []
    for name in ("position", "velocity", "acceleration"):
        if not hasattr(value, name):
            return f"got {got(value)}"
        problem = vector_problem(getattr(value, name), shape)
        if problem:
            parts.append(f"{name}: {problem}")
    return "; ".join(parts)


@dataclass(frozen=True)
class Returns:
    """What one hook must return.

    Attributes:
        expected: The failure message's words for it (``{size}``: the contract's size); ""
            when the hook returns nothing the guard checks.
        check: ``check(value, size, args)``: "" when fine, else what was got instead; None
            checks nothing (the hook is still guarded against raising).
    """

    expected: str = ""
    check: Check | None = None


def any_value(expected: str = "") -> Returns:
    """A hook whose value is not checked (``reset``, ``describe``, ``info`` …)."""
    return Returns(expected)


def vector(what: str, *dims: Dim, words: str = "") -> Returns:
    """A finite float array of shape ``dims`` (default ``(SIZE,)``), e.g. τ [N·m]."""
    shape = dims or (SIZE,)
    return Returns(
        words or f"{what}: {VECTOR}", lambda v, n, a: vector_problem(v, _shape(shape, n, a))
    )


def number(words: str) -> Returns:
    """One finite real number, e.g. f_d [N]."""
    return Returns(words, lambda v, n, a: number_problem(v))


def norms() -> Returns:
    """``state_norms()``: a dict of names to finite real numbers."""
    return Returns(
        "a dict {{name: one finite real number}} (norms of the adaptive states, logged)",
        lambda v, n, a: _norms_problem(v),
    )


def motion(words: str, *dims: Dim) -> Returns:
    """A :class:`~impedance_lab.trajectories.DesiredMotion` of three arrays shaped ``dims``."""
    return Returns(words, lambda v, n, a: _motion_problem(v, _shape(dims, n, a)))


@dataclass(frozen=True)
class Contract:
    """The hooks of a plug-in concept and what each returns (see the module docstring).

    Attributes:
        size: The length of the concept's vectors: a dotted attribute path of the
            :class:`~impedance_lab.plugins.BuildContext` (``robot.nv``, ``plant_robot.nv``,
            ``robot.n_task``) or a number (3: a force in world axes).
        hooks: Hook name to what it returns, in the order they are guarded.
        hint: Added to the message when a hook raises numpy's "… is read-only" ValueError
            (why its inputs are read-only and what to do); "" for none.
    """

    size: str | int
    hooks: dict[str, Returns] = field(default_factory=dict)
    hint: str = ""

    def size_in(self, ctx: Any) -> int:
        """The contract's size under a build context ``ctx``."""
        if isinstance(self.size, int):
            return self.size
        return int(operator.attrgetter(self.size)(ctx))

"""State in and out: every stateful part of the loop as a flat vector with named entries.

A part with memory between control periods (a controller's estimates and integrals, the outer
loop's target, a sensor's filter, a delay line, ...) exposes it as

* ``state_names() -> tuple[str, ...]``: one name per entry, e.g. ``p_hat[3]``, ``A[0,1]``;
* ``state_groups() -> tuple[str, ...]``: one of :data:`GROUPS` per entry;
* ``state() -> np.ndarray``: a copy of the entries, shape (n,);
* ``set_state(z)``: put them back; a ``z`` of the wrong size raises
  :class:`~impedance_lab.exceptions.StateSizeError` naming the part, expected and got.

A part without memory returns ``()`` and an empty vector (the base classes' defaults): a
user's plug-in that declares nothing has no state as far as the period map is concerned.

Memory that is empty before a first sample (a filter not yet primed, a trapezoid's previous
sample, a delay line before its first input) takes a flag entry (``<name>.set``: 1.0 held,
0.0 empty; read back as held when > 0.5) followed by its values (0.0 while empty).

:class:`StateLayout` turns a list of :class:`StateField` into those names and does the
packing; a part lists its fields and reads/writes its attributes, nothing more. Packing copies
the floats: ``set_state(state())`` restores a part bit for bit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .exceptions import StateSizeError

__all__ = [
    "GROUPS",
    "StateField",
    "StateLayout",
    "Stateful",
    "check_state_size",
]

#: The groups of the state's entries (the stability analysis sums participation per group).
GROUPS = ("plant", "outer_loop", "adaptation", "integrals", "filters", "delays")


@dataclass(frozen=True)
class StateField:
    """One named array of a part's state.

    Attributes:
        label: Its name (``p_hat``, ``A``, ``line``).
        shape: Its shape: () a scalar, (n,) a vector named ``label[i]``, (r, c) a matrix
            named ``label[i,j]`` (row-major).
        group: One of :data:`GROUPS`.
        flag: The flag entry this field shares with others, for memory that may be empty
            (None: always held).
    """

    label: str
    shape: tuple[int, ...]
    group: str
    flag: str | None = None

    @property
    def size(self) -> int:
        return int(np.prod(self.shape)) if self.shape else 1

    def names(self) -> tuple[str, ...]:
        if not self.shape:
            return (self.label,)
        if len(self.shape) == 1:
            return tuple(f"{self.label}[{i}]" for i in range(self.shape[0]))
        r, c = self.shape
        return tuple(f"{self.label}[{i},{j}]" for i in range(r) for j in range(c))


class StateLayout:
    """The flat layout of a list of fields: names, groups, packing and unpacking.

    Args:
        fields: In order; fields sharing a ``flag`` get one flag entry, before the first.
    """

    def __init__(self, fields: Sequence[StateField]) -> None:
        self.fields = tuple(fields)
        names: list[str] = []
        groups: list[str] = []
        self._slices: list[tuple[int | None, slice]] = []
        flags: dict[str, int] = {}
        for f in self.fields:
            assert f.group in GROUPS, f.group
            flag_at = None
            if f.flag is not None:
                if f.flag not in flags:
                    flags[f.flag] = len(names)
                    names.append(f"{f.flag}.set")
                    groups.append(f.group)
                flag_at = flags[f.flag]
            start = len(names)
            names.extend(f.names())
            groups.extend([f.group] * f.size)
            self._slices.append((flag_at, slice(start, start + f.size)))
        self.names, self.groups, self.size = tuple(names), tuple(groups), len(names)

    def pack(self, values: Sequence) -> np.ndarray:
        """The flat vector of ``values`` (one per field; None for empty memory)."""
        z = np.zeros(self.size)
        for (flag_at, sl), value in zip(self._slices, values, strict=True):
            if value is None:
                continue
            if flag_at is not None:
                z[flag_at] = 1.0
            z[sl] = np.asarray(value, float).ravel()
        return z

    def unpack(self, z: np.ndarray) -> list:
        """One fresh array per field (its shape; a float for a scalar; None for empty memory)."""
        out: list = []
        for f, (flag_at, sl) in zip(self.fields, self._slices, strict=True):
            if flag_at is not None and not z[flag_at] > 0.5:
                out.append(None)
            elif not f.shape:
                out.append(float(z[sl][0]))
            else:
                out.append(np.array(z[sl], dtype=float).reshape(f.shape))
        return out


def check_state_size(part: str, z, expected: int) -> np.ndarray:
    """``z`` as a float vector of ``expected`` entries.

    Raises:
        StateSizeError: ``z`` has another number of entries (or is not a vector); its
            ``name`` is ``"<part> state vector"``, ``expected`` and ``got`` the shapes (n,).
    """
    arr = np.asarray(z, dtype=float)
    if arr.ndim != 1 or arr.shape[0] != expected:
        raise StateSizeError(f"{part} state vector", (int(expected),), (int(arr.size),))
    return arr


class Stateful:
    """The state interface with a :class:`StateLayout`: a part lists :meth:`state_fields`,
    reads them in :meth:`state_values` and writes them in :meth:`put_state_values`; the
    defaults are a part without state."""

    def state_fields(self) -> tuple[StateField, ...]:
        """The fields of this part's state, in order (none by default)."""
        return ()

    def state_values(self) -> list:
        """The current value of each field (None for empty memory)."""
        return []

    def put_state_values(self, values: list) -> None:
        """Set each field from ``values`` (fresh arrays, None for empty memory)."""

    def state_layout(self) -> StateLayout:
        return StateLayout(self.state_fields())

    def state_names(self) -> tuple[str, ...]:
        """One name per entry of :meth:`state` (``()`` for a part without state)."""
        return self.state_layout().names

    def state_groups(self) -> tuple[str, ...]:
        """One of :data:`GROUPS` per entry of :meth:`state`."""
        return self.state_layout().groups

    def state(self) -> np.ndarray:
        """A copy of this part's state, shape (len(state_names()),)."""
        return self.state_layout().pack(self.state_values())

    def set_state(self, z) -> None:
        """Set this part's state from ``z`` (as :meth:`state` returns it).

        Raises:
            StateSizeError: ``z`` has the wrong number of entries.
        """
        layout = self.state_layout()
        z = check_state_size(type(self).__name__, z, layout.size)
        if layout.size:
            self.put_state_values(layout.unpack(z))


class StatefulChain(Stateful):
    """The state of a chain of stateful stages (``self.stages``, in order): every stage's
    fields, each named ``stage<i>.<name>``, the stages' values one after the other."""

    stages: list

    def state_fields(self) -> tuple[StateField, ...]:
        """Every stage's fields, each named ``stage<i>.<name>``."""
        return tuple(
            StateField(f"stage{i}.{f.label}", f.shape, f.group,
                       None if f.flag is None else f"stage{i}.{f.flag}")
            for i, stage in enumerate(self.stages)
            for f in stage.state_layout().fields
        )  # fmt: skip

    def state_values(self) -> list:
        return [v for stage in self.stages for v in stage.state_values()]

    def put_state_values(self, values: list) -> None:
        for stage in self.stages:
            k = len(stage.state_layout().fields)
            stage.put_state_values(values[:k])
            values = values[k:]

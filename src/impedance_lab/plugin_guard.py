"""A user's plug-in failing is the user's error: named, with the user's own frames.

Every plug-in a config names is built through :func:`build_plugin`. A plug-in that ships with
impedance_lab is built and returned untouched (no cost at all). A user's plug-in (a class
whose module is not part of this package: a ``./file.py:Class``, an import path or a
third-party entry point) is built inside a guard, and the guard returns its *guarded twin*: an
instance of a guarded subclass of the user's class (same name, same attributes, ``isinstance``
unchanged) that shares the plug-in's state (its ``__dict__``; the user's object and class are
never changed). The twin's hooks are the ones its concept's base class declares in its
:class:`~impedance_lab.contract.Contract` (:mod:`impedance_lab.contract`), and each

* turns anything the user's code raises (``sys.exit`` included) into :class:`PluginFailure`,
* checks what the hook returned against the contract (a controller's τ a float array of shape
  (nv,), a sensor's reading one of shape (3,), a force profile's value one real number …).

:class:`PluginFailure` names the plug-in (``file:Class``), the hook, the control step and time
(which the loop running publishes on :data:`LOOP_CLOCK`: the Python loop every period, the
compiled loop's host of a Python controller at each call), what was expected, and carries the
user's own traceback frames (frames of this package, the standard library and installed
packages are left out). The CLI prints its one-line message, then those frames, and exits
with :data:`EXIT_PLUGIN`.

The guard costs a plain Python call and a shape check per hook call of a user's plug-in; the
built-ins are never wrapped.
"""

from __future__ import annotations

import inspect
import math
import numbers
import sys
import sysconfig
import threading
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .contract import Contract, Returns
from .exceptions import ImpedanceLabError, PluginFailure, Terminated
from .plugin_sources import one_line

__all__ = [
    "EXIT_PLUGIN",
    "GUARDED",
    "LOOP_CLOCK",
    "GuardInfo",
    "LoopClock",
    "build_plugin",
    "is_user_class",
    "user_frames",
]

#: Exit code of the CLI when a user's plug-in fails (documented in README's exit-code table).
EXIT_PLUGIN = 4

_PACKAGE = Path(__file__).resolve().parent
_LIBRARY_ROOTS = tuple(
    {_PACKAGE}
    | {
        Path(p).resolve()
        for key in ("stdlib", "platstdlib", "purelib", "platlib")
        if (p := sysconfig.get_paths().get(key))
    }
)


#: Set in the namespace of the guard's subclass of a user's plug-in class.
GUARDED = "_impedance_lab_guarded"


def is_user_class(cls: type) -> bool:
    """True for a class that does not ship with impedance_lab (a user's plug-in)."""
    return (getattr(cls, "__module__", "") or "").split(".")[0] != "impedance_lab"


def _is_user_file(filename: str) -> bool:
    if not filename or filename.startswith("<"):
        return False
    try:
        path = Path(filename).resolve()
    except (OSError, ValueError):
        return False
    return not any(path == root or path.is_relative_to(root) for root in _LIBRARY_ROOTS)


def user_frames(tb: Any) -> list[traceback.FrameSummary]:
    """The frames of a traceback that are the user's own code (not this package, the
    standard library or an installed package)."""
    return [f for f in traceback.extract_tb(tb) if _is_user_file(f.filename)]


@dataclass(frozen=True)
class GuardInfo:
    """What a guarded plug-in's messages say about it.

    Attributes:
        label: The plug-in as the config names it, ``file.py:Class`` or ``module:Class``.
        concept: "controller", "sensor model", ...
        section: Its dotted config key, e.g. ``environment.sensor_faults[0]``.
        dt: Control period T_s [s] (turns a time into a step number).
        size: Length of the vectors it must return (nv, n or 3).
    """

    label: str
    concept: str
    section: str
    dt: float
    size: int


class LoopClock(threading.local):
    """The period the simulation loop of this thread is at, published by the loop itself.

    The Python loop (:func:`~impedance_lab.simulation.simulator.simulate`) sets ``k`` and
    ``t`` every period; the compiled loop's host of a Python controller sets them at each call
    (from the C++ loop's sample time; ``by_time`` True); outside a loop both are None.

    Attributes:
        k: The control step k (None outside a loop).
        t: Its time t_k = k T_s [s] (None outside a loop).
        by_time: True when the step was not published but follows from ``t`` (the compiled
            loop's host): the messages then say "at t = … s (step k)".
    """

    def __init__(self) -> None:
        self.k: int | None = None
        self.t: float | None = None
        self.by_time = False

    @contextmanager
    def running(self, by_time: bool = False) -> Iterator[LoopClock]:
        """While a loop runs: its ``k``, ``t`` are published; then the previous ones again."""
        saved = (self.k, self.t, self.by_time)
        self.by_time = by_time
        try:
            yield self
        finally:
            self.k, self.t, self.by_time = saved


#: The clock the loops publish to and the guard reads (one per thread).
LOOP_CLOCK = LoopClock()


# --------------------------------------------------------------------------- where it failed
def _when(info: GuardInfo, hook: str, args: tuple) -> str:
    """'at step k (t = … s)' from :data:`LOOP_CLOCK`, else read from the hook's arguments."""
    clock = LOOP_CLOCK
    if clock.k is not None and clock.t is not None and not clock.by_time:
        return f"at step {clock.k} (t = {clock.t:.4f} s)"
    t = clock.t
    if t is None and hook == "compute" and args and hasattr(args[0], "t"):
        t = args[0].t
    elif t is None and hook == "__call__" and args and isinstance(args[0], numbers.Real):
        t = float(args[0])
    if t is not None and math.isfinite(t) and info.dt > 0:
        return f"at t = {t:.4f} s (step {math.floor(t / info.dt + 1e-9)})"
    if hook == "sample" and args:
        times = np.asarray(args[0], float).reshape(-1)
        if times.size:
            return f"tabulating t = {times[0]:.4f} … {times[-1]:.4f} s"
    return "before or after the control loop"


def _users(klass: type) -> bool:
    """True for a class defined in a file of the user's (see :func:`user_frames`)."""
    module = sys.modules.get(klass.__module__)
    return _is_user_file(getattr(module, "__file__", None) or "")


def _definition(cls: type, name: str) -> list[traceback.FrameSummary]:
    """Where the user defined ``name`` (or else the class): the frame to show when there is
    no traceback into the user's code (a wrong return value, a call that did not fit)."""
    owner = next((k for k in cls.__mro__ if name in vars(k) and _users(k)), None)
    target: Any = vars(owner)[name] if owner is not None else None
    target = getattr(target, "__func__", target)
    if target is None:
        target = next((k for k in cls.__mro__ if _users(k)), None)
    if target is None:
        return []
    try:
        file = inspect.getsourcefile(target) or ""
        _, line = inspect.getsourcelines(target)
    except (OSError, TypeError):
        return []
    return [traceback.FrameSummary(file, line, getattr(target, "__name__", name))]


def _failure(
    info: GuardInfo, hook: str, when: str, detail: str, expected: str, frames: list
) -> PluginFailure:
    head = f"{info.concept} plug-in {info.label} ({info.section}) failed {when} in {hook}()"
    text = f"{head}: {detail}"
    if expected:
        text += f"; expected {expected.format(size=info.size)}"
    text = " ".join(text.split())
    text = text if len(text) <= 2000 else text[:1997] + "..."
    return PluginFailure(text, info.label, hook, frames)


def _exception_text(exc: BaseException) -> str:
    if isinstance(exc, SystemExit):
        return f"it called sys.exit({exc.code!r})"
    text = str(exc)
    if "did not match C++ signature" in text:  # Boost.Python: keep the call, not the signature
        call = " ".join(text.split("did not match C++ signature")[0].split())
        return f"{type(exc).__name__}: {call}: wrong argument types for this C++ function"[:300]
    return one_line(exc)


# --------------------------------------------------------------------------- wrapping
def _wrap(cls: type, hook: str, returns: Returns, info: GuardInfo, hint: str, original=None):
    """The guarded ``hook`` of ``cls``: the user's own (or ``original``) inside the checks."""
    original = original if original is not None else getattr(cls, hook)
    expected, check, size = returns.expected, returns.check, info.size

    def guarded(self, *args, **kwargs):
        try:
            out = original(self, *args, **kwargs)
        except PluginFailure:
            raise  # a guarded hook called by another (sample() calling __call__): named once
        except Terminated:
            raise  # the CLI's own exit on SIGTERM, arriving while the plug-in ran: not its fault
        except (Exception, SystemExit) as exc:
            frames = user_frames(exc.__traceback__) or _definition(cls, hook)
            when = _when(info, hook, args)
            detail = _exception_text(exc)
            if hint and isinstance(exc, ValueError) and "read-only" in detail:
                detail += f" ({hint})"
            raise _failure(info, hook, when, detail, expected, frames) from None
        if check is not None:
            problem = check(out, size, args)
            if problem:
                when = _when(info, hook, args)
                raise _failure(
                    info, hook, when, problem, expected, _definition(cls, hook)
                ) from None
        return out

    guarded.__name__ = hook
    guarded.__qualname__ = f"{cls.__qualname__}.{hook}"
    guarded.__doc__ = original.__doc__
    return guarded


def _owner(cls: type, name: str) -> type | None:
    return next((k for k in cls.__mro__ if name in vars(k)), None)


def _generic_sample(cls: type, base: type) -> Any:
    """The base's one-call-per-time ``sample`` when a user's class overrides ``__call__`` of a
    built-in profile but inherits that profile's array ``sample``: the compiled engine, which
    tabulates with ``sample``, then sees the user's profile too (else it would run the
    built-in one). None when ``sample`` is the user's own or already the generic one."""
    call_owner, sample_owner = _owner(cls, "__call__"), _owner(cls, "sample")
    if call_owner is None or sample_owner is None or sample_owner is base:
        return None
    mro = cls.__mro__
    if is_user_class(call_owner) and mro.index(call_owner) < mro.index(sample_owner):
        return vars(base).get("sample")
    return None


def _guarded_class(cls: type, info: GuardInfo, contract: Contract, base: type) -> type:
    """A subclass of ``cls`` (same name, module and layout) whose hooks are guarded."""
    namespace: dict[str, Any] = {
        "__slots__": (),
        "__module__": cls.__module__,
        "__qualname__": cls.__qualname__,
        "__doc__": cls.__doc__,
        GUARDED: True,  # marks the guard's own subclass (its hooks wrap the user's class's)
    }
    for hook, returns in contract.hooks.items():
        if callable(getattr(cls, hook, None)):
            original = _generic_sample(cls, base) if hook == "sample" else None
            namespace[hook] = _wrap(cls, hook, returns, info, contract.hint, original)
    meta: Any = type(cls)
    return meta(cls.__name__, (cls,), namespace)


def _slots(cls: type) -> list[str]:
    names = []
    for klass in cls.__mro__:
        slots = vars(klass).get("__slots__", ())
        names += [slots] if isinstance(slots, str) else list(slots)
    return [n for n in names if n not in ("__dict__", "__weakref__")]


def _guard_object(obj: Any, info: GuardInfo, contract: Contract, base: type) -> Any:
    """The guarded twin of ``obj``: an instance of its guarded subclass sharing ``obj``'s
    state (its ``__dict__``, or a copy of its slots); ``obj`` and its class stay as they are.
    ``obj`` itself when its class cannot be subclassed that way (a C extension type, a custom
    metaclass)."""
    cls = type(obj)
    try:
        twin: Any = object.__new__(_guarded_class(cls, info, contract, base))
        if hasattr(obj, "__dict__"):
            object.__setattr__(twin, "__dict__", obj.__dict__)
        for name in _slots(cls):
            if hasattr(obj, name):
                object.__setattr__(twin, name, getattr(obj, name))
    except TypeError:  # an exotic class: left as it is
        return obj
    return twin


def _label(kind: str, registry: Any) -> str:
    if ":" not in kind:
        return f"{kind!r} ({registry.origin(kind)})"
    module, _, attr = kind.rpartition(":")
    if module.endswith(".py"):
        try:
            module = str(Path(module).resolve().relative_to(Path.cwd()))
        except ValueError:
            pass
    return f"{module}:{attr}"


def build_plugin(registry: Any, config: Any, key: str, ctx: Any) -> Any:
    """Build the plug-in ``config`` names (its ``kind``) with its ``from_config``, under
    ``ctx``; a user's plug-in is built inside the guard and returned guarded.

    Raises:
        ConfigError: Unknown kind, or the plug-in's own ``from_config`` refusing its config.
        PluginFailure: A user's plug-in whose builder (``__init__`` included) failed.
    """
    cls = registry.get(config.kind, f"{key}.kind")
    if not is_user_class(cls):
        return cls.from_config(config, ctx)
    contract: Contract = registry.base.contract  # declared by the concept's base class
    info = GuardInfo(
        _label(config.kind, registry), registry.concept, key, float(ctx.dt), contract.size_in(ctx)
    )
    try:
        obj = cls.from_config(config, ctx)
    except (ImpedanceLabError, Terminated):
        raise  # the plug-in refusing its config (exit 2), or the CLI's own SIGTERM exit
    except (Exception, SystemExit) as exc:
        keys = [k for k in type(config).model_fields if k != "kind"]
        expected = (
            f"from_config to build it, and __init__ to take every key of its Config "
            f"({', '.join(keys) or 'none'})"
        )
        frames = user_frames(exc.__traceback__) or _definition(cls, "__init__")
        detail = _exception_text(exc)
        raise _failure(info, "from_config", "while being built", detail, expected, frames) from None
    return _guard_object(obj, info, contract, registry.base)

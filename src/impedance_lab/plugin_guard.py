"""A user's plug-in failing is the user's error: named, with the user's own frames.

Every plug-in a config names is built through :func:`build_plugin`. A plug-in that ships with
impedance_lab is built and returned untouched (no cost at all). A user's plug-in (a class
whose module is not part of this package: a ``./file.py:Class``, an import path or a
third-party entry point) is built inside a guard, and the object it returns gets a guarded
subclass of its own class (same name, same attributes, ``isinstance`` unchanged; only
``__class__`` is swapped) whose hooks

* turn anything the user's code raises (``sys.exit`` included) into :class:`PluginFailure`,
* check what the hook returned: a controller's or an actuator's τ a float array of shape
  (nv,), a controller's ``state_norms()`` a dict of finite real numbers, a sensor's reading one of shape (3,), a position profile's ``DesiredMotion`` three of
  shape (n,), a force or stiffness profile's value one real number, all finite.

:class:`PluginFailure` names the plug-in (``file:Class``), the hook, the control step and time
(read from the simulation loop's frame, so the loop itself needs no bookkeeping), what was
expected, and carries the user's own traceback frames (frames of this package, the standard
library and installed packages are left out). The CLI prints its one-line message, then
those frames, and exits with :data:`EXIT_PLUGIN`.

The guard costs a plain Python call and a shape check per hook call of a user's plug-in; the
built-ins are never wrapped.
"""

from __future__ import annotations

import inspect
import math
import numbers
import sys
import sysconfig
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .exceptions import ImpedanceLabError, PluginFailure, Terminated

__all__ = ["EXIT_PLUGIN", "GUARDED", "GuardInfo", "build_plugin", "is_user_class", "user_frames"]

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


# --------------------------------------------------------------------------- output checks
def _got(value: Any) -> str:
    if value is None:
        return "None"
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    text = repr(value)
    text = text if len(text) <= 60 else text[:57] + "..."
    return f"a {type(value).__name__} {text}"


def _vector_problem(value: Any, shape: tuple[int, ...]) -> str:
    """'' when ``value`` is a finite float array of ``shape``, else what it is instead."""
    if not isinstance(value, np.ndarray) or value.shape != shape or value.dtype.kind != "f":
        return f"got {_got(value)}"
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


def _number_problem(value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return f"got {_got(value)}"
    if not math.isfinite(value):
        return f"got {value}"
    return ""


def _norms_problem(value: Any) -> str:
    """'' when ``value`` is a dict of names to finite real numbers (``state_norms()``)."""
    if not isinstance(value, dict):
        return f"got {_got(value)}"
    for name, number in value.items():
        if not isinstance(name, str):
            return f"got the name {name!r}, not a string"
        problem = _number_problem(number)
        if problem:
            return f"{name!r}: {problem}"
    return ""


def _motion_problem(value: Any, shape: tuple[int, ...]) -> str:
    parts = []
    for name in ("position", "velocity", "acceleration"):
        if not hasattr(value, name):
            return f"got {_got(value)}"
        problem = _vector_problem(getattr(value, name), shape)
        if problem:
            parts.append(f"{name}: {problem}")
    return "; ".join(parts)


def _times(args: tuple) -> tuple[int, ...]:
    return np.shape(args[0]) if args else ()


# hook -> (what it must return, check(info, value, args) -> problem or "")
Check = Callable[[GuardInfo, Any, tuple], str]
_VECTOR = "a numpy float array of shape ({size},), finite"
_HOOKS: dict[str, dict[str, tuple[str, Check | None]]] = {
    "controller": {
        "compute": (f"τ [N·m]: {_VECTOR}", lambda i, v, a: _vector_problem(v, (i.size,))),
        "reset": ("", None),
        "info": ("", None),
        "state_norms": (
            "a dict {{name: one finite real number}} (norms of the adaptive states, logged)",
            lambda i, v, a: _norms_problem(v),
        ),
    },
    "actuator model": {
        "apply": (f"applied τ [N·m]: {_VECTOR}", lambda i, v, a: _vector_problem(v, (i.size,))),
        "reset": ("", None),
        "describe": ("", None),
    },
    "sensor model": {
        "measure": (f"a force reading [N]: {_VECTOR}", lambda i, v, a: _vector_problem(v, (3,))),
        "reset": ("", None),
        "describe": ("", None),
    },
    "position profile": {
        "__call__": (
            "a DesiredMotion(position, velocity, acceleration) [m | rad, /s, /s²], each " + _VECTOR,
            lambda i, v, a: _motion_problem(v, (i.size,)),
        ),
        "sample": (
            "a DesiredMotion of arrays of shape (len(times), {size}), finite",
            lambda i, v, a: _motion_problem(v, (*_times(a), i.size)),
        ),
    },
    "force profile": {
        "__call__": ("f_d [N]: one finite real number", lambda i, v, a: _number_problem(v)),
        "sample": (
            "f_d [N]: a float array shaped like times, finite",
            lambda i, v, a: _vector_problem(v, _times(a)),
        ),
    },
    "stiffness profile": {
        "__call__": ("K_e [N/m]: one finite real number", lambda i, v, a: _number_problem(v)),
        "sample": (
            "K_e [N/m]: a float array shaped like times, finite",
            lambda i, v, a: _vector_problem(v, _times(a)),
        ),
    },
    "disturbance profile": {
        "__call__": (
            f"a force [N] or torque [N·m] in world axes: {_VECTOR}",
            lambda i, v, a: _vector_problem(v, (3,)),
        ),
        "sample": (
            "a float array of shape (len(times), 3) [N | N·m], finite",
            lambda i, v, a: _vector_problem(v, (*_times(a), 3)),
        ),
    },
    "surface": {
        "signed_distance": ("s(p) [m]: one finite real number", lambda i, v, a: _number_problem(v)),
        "normal_at": (
            f"the unit outward normal n(p) [-]: {_VECTOR}",
            lambda i, v, a: _vector_problem(v, (3,)),
        ),
        "distance_and_normal": ("(s(p) [m], n(p) [-])", None),
    },
}


# --------------------------------------------------------------------------- where it failed
def _when(info: GuardInfo, hook: str, args: tuple) -> str:
    """'at step k (t = … s)', read from the simulation loop's frame when there is one."""
    frame: Any = sys._getframe(2)
    while frame is not None:
        if frame.f_code.co_name == "simulate" and "k" in frame.f_locals:
            k, t = frame.f_locals["k"], frame.f_locals.get("t")
            if isinstance(k, int) and isinstance(t, float):
                return f"at step {k} (t = {t:.4f} s)"
        frame = frame.f_back
    t = None
    if hook == "compute" and args and hasattr(args[0], "t"):
        t = args[0].t
    elif hook == "__call__" and args and isinstance(args[0], numbers.Real):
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
    from .plugins import _one_line

    if isinstance(exc, SystemExit):
        return f"it called sys.exit({exc.code!r})"
    text = str(exc)
    if "did not match C++ signature" in text:  # Boost.Python: keep the call, not the signature
        call = " ".join(text.split("did not match C++ signature")[0].split())
        return f"{type(exc).__name__}: {call}: wrong argument types for this C++ function"[:300]
    return _one_line(exc)


# --------------------------------------------------------------------------- wrapping
def _wrap(cls: type, hook: str, expected: str, check: Check | None, info: GuardInfo, original=None):
    original = original if original is not None else getattr(cls, hook)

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
            if (
                info.concept == "controller"
                and isinstance(exc, ValueError)
                and "read-only" in detail
            ):
                detail += (
                    " (the sample and target a controller receives are read-only, on both "
                    "engines: copy an array first, e.g. np.array(sample.q), to change it)"
                )
            raise _failure(info, hook, when, detail, expected, frames) from None
        if check is not None:
            problem = check(info, out, args)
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


def _guard_object(obj: Any, info: GuardInfo, base: type | None = None) -> Any:
    """``obj`` with its class swapped for a guarded subclass (``obj`` itself when its class
    cannot be subclassed that way)."""
    cls = type(obj)
    namespace: dict[str, Any] = {
        "__slots__": (),
        "__module__": cls.__module__,
        "__qualname__": cls.__qualname__,
        "__doc__": cls.__doc__,
        GUARDED: True,  # marks the guard's own subclass (its hooks wrap the user's class's)
    }
    for hook, (expected, check) in _HOOKS[info.concept].items():
        if callable(getattr(cls, hook, None)):
            original = _generic_sample(cls, base) if hook == "sample" and base else None
            namespace[hook] = _wrap(cls, hook, expected, check, info, original)
    try:
        meta: Any = type(cls)
        guarded = meta(cls.__name__, (cls,), namespace)
        obj.__class__ = guarded
    except TypeError:  # an exotic class (a C extension, a custom metaclass): left as it is
        pass
    return obj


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


def _size(concept: str, ctx: Any) -> int:
    if concept == "controller":
        return int(ctx.robot.nv)
    if concept == "actuator model":
        return int(ctx.plant_robot.nv)
    if concept == "position profile":
        return int(ctx.robot.n_task)
    return 3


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
    info = GuardInfo(
        _label(config.kind, registry),
        registry.concept,
        key,
        float(ctx.dt),
        _size(registry.concept, ctx),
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
    return _guard_object(obj, info, registry.base)

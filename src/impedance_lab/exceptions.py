"""Every error a user can cause, rooted at :class:`ImpedanceLabError`.

Each exception carries the data a caller needs to act on it (the bad path, the frames that do
exist, the dotted config key, ...) and its message says what was expected. The CLI turns any
:class:`ImpedanceLabError` into a one-line message and a non-zero exit code, never a traceback.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "ConfigError",
    "ControllerError",
    "EngineInputError",
    "FrameNotFound",
    "ImpedanceLabError",
    "NotCompilable",
    "OutputError",
    "OutputExistsError",
    "ParameterizationError",
    "PluginConflict",
    "PluginError",
    "PluginFailure",
    "RobotNotFound",
    "SchedulerError",
    "ShapeError",
    "SimulationDiverged",
    "SingularConfiguration",
    "StateSizeError",
    "SweepBusy",
    "SweepError",
    "SweepFolderDamaged",
    "SweepTooLarge",
    "TaskSpaceError",
    "Terminated",
    "URDFError",
    "ViewerError",
    "VizUnavailable",
]


class ImpedanceLabError(Exception):
    """Root of every error this package raises on purpose."""


class URDFError(ImpedanceLabError):
    """A URDF file is missing, unreadable or malformed.

    Attributes:
        source: The path (or ``"<string>"``) that failed.
        reason: What went wrong, in words.
    """

    def __init__(self, source: str, reason: str) -> None:
        self.source = source
        self.reason = reason
        super().__init__(f"cannot load URDF {source}: {reason}")


class RobotNotFound(ImpedanceLabError):
    """A stock robot name that example-robot-data does not ship.

    Attributes:
        name: The requested name.
        available: The names that do exist.
    """

    def __init__(self, name: str, available: Sequence[str]) -> None:
        self.name = name
        self.available = list(available)
        shown = ", ".join(self.available[:40]) + (" ..." if len(self.available) > 40 else "")
        super().__init__(f"no stock robot {name!r} in example-robot-data; available: {shown}")


class FrameNotFound(ImpedanceLabError):
    """A frame name that the robot model does not have.

    Attributes:
        frame: The requested frame name.
        available: Every frame name of the model.
    """

    def __init__(self, frame: str, available: Sequence[str]) -> None:
        self.frame = frame
        self.available = list(available)
        super().__init__(
            f"frame {frame!r} not found in the robot model; frames are: {', '.join(self.available)}"
        )


class ShapeError(ImpedanceLabError):
    """An array argument of the wrong shape.

    Attributes:
        name: The argument's name.
        expected: The expected shape.
        got: The shape that was passed.
    """

    def __init__(self, name: str, expected: tuple[int, ...], got: tuple[int, ...]) -> None:
        self.name = name
        self.expected = expected
        self.got = got
        super().__init__(f"{name}: expected shape {expected}, got {got}")


class StateSizeError(ShapeError):
    """A state vector of the wrong size for a part's ``set_state``: ``name`` names the part."""


class TaskSpaceError(ImpedanceLabError):
    """Task coordinates that are not a non-empty, duplicate-free subset of the tool's 6-D ones.

    Attributes:
        axes: The requested coordinates.
        available: The valid coordinate names.
    """

    def __init__(self, axes: Sequence[str], available: Sequence[str]) -> None:
        self.axes = list(axes)
        self.available = list(available)
        super().__init__(
            f"task axes {self.axes} are invalid: choose distinct names among {self.available}"
        )


class ParameterizationError(ImpedanceLabError):
    """A robot does not fit a named parameterization (e.g. the paper's 5-parameter set)."""


def _shown(source: str) -> str:
    """A shipped file by its shipped name (``paper/dac_2ms``), never the install's path."""
    try:
        from .resources import display_source

        return display_source(source)
    except Exception:  # a message must never fail to format
        return source


class ConfigError(ImpedanceLabError):
    """An experiment configuration that cannot be used.

    Attributes:
        problems: ``(dotted_key, message)`` pairs, one per problem found.
        source: The file the configuration came from, if any.
    """

    def __init__(self, problems: Sequence[tuple[str, str]], source: str | None = None) -> None:
        self.problems = list(problems)
        self.source = source
        where = f" in {_shown(source)}" if source else ""
        lines = [f"{key}: {msg}" if key else msg for key, msg in self.problems]
        if len(lines) == 1:
            super().__init__(f"invalid configuration{where}: {lines[0]}")
        else:  # still one line: the CLI prints every error on a single line
            super().__init__(
                f"invalid configuration{where} ({len(lines)} problems): " + "; ".join(lines)
            )


class PluginConflict(ImpedanceLabError):
    """Two plug-ins claim the same kind.

    Attributes:
        concept: What kind of plug-in ("controller", "stiffness profile", ...).
        kind: The contested kind.
        claimants: Where each claimant comes from (entry point value and distribution).
    """

    def __init__(self, concept: str, kind: str, claimants: Sequence[str]) -> None:
        self.concept = concept
        self.kind = kind
        self.claimants = list(claimants)
        super().__init__(
            f"two {concept} plug-ins claim the kind {kind!r}: {' and '.join(self.claimants)}; "
            "uninstall or rename one of them"
        )


class PluginError(ImpedanceLabError):
    """An installed plug-in (entry point) that does not import or is not a plug-in class."""


class PluginFailure(ImpedanceLabError):
    """A user's plug-in that raised, or returned something it must not, while a run was built
    or simulated: the user's error, not this package's.

    Attributes:
        plugin: The plug-in as the config names it (``file.py:Class``, ``module:Class``).
        hook: The method that failed (``compute``, ``measure``, ``from_config``, ...).
        frames: The user's own traceback frames (``traceback.FrameSummary``), innermost last.
    """

    def __init__(self, message: str, plugin: str, hook: str, frames=()) -> None:
        self.plugin = plugin
        self.hook = hook
        self.frames = list(frames)
        super().__init__(message)

    def __reduce__(self):  # picklable (a sweep's worker sends it to the client)
        return (type(self), (str(self), self.plugin, self.hook, self.frames))

    def format_frames(self) -> str:
        """The user's frames as Python prints them (``File "…", line N, in f`` and the line)."""
        import traceback

        return "".join(traceback.format_list(self.frames))


class ControllerError(ImpedanceLabError):
    """A controller that cannot be built from the given robot and gains."""


class EngineInputError(ImpedanceLabError, ValueError):
    """An input the compiled engine refuses before it reaches C++: a profile, state or gain
    that is not finite or has the wrong shape (a user's plug-in returning NaN, say), named."""


class NotCompilable(ImpedanceLabError):
    """A part of an experiment cannot run on the compiled engine (the run takes the Python
    loop instead). Raised by a ``to_compiled`` that cannot compile this instance.

    Attributes:
        part: What the part is (``controller``, ``sensor``, …) and its class.
        why: The reason, one phrase.
    """

    def __init__(self, part: str, why: str) -> None:
        self.part = part
        self.why = why
        super().__init__(f"{part}: {why}")


class SingularConfiguration(ImpedanceLabError):
    """The task Jacobian became too ill-conditioned to invert.

    Attributes:
        t: Time of the sample [s].
        q: Joint positions at that sample [rad], shape (nq,).
        sigma_min: Smallest singular value of the task Jacobian [m/rad].
        bound: The configured lower bound [m/rad].
    """

    def __init__(self, t: float, q, sigma_min: float, bound: float) -> None:
        self.t = t
        self.q = q
        self.sigma_min = sigma_min
        self.bound = bound
        qs = ", ".join(f"{v:+.4f}" for v in q)
        super().__init__(
            f"task Jacobian near-singular at t = {t:.4f} s, q = [{qs}] rad: smallest singular "
            f"value {sigma_min:.3e} < min_singular_value {bound:.3e}"
        )


class SimulationDiverged(ImpedanceLabError):
    """A simulation stopped early; the log up to ``t`` is kept in ``result``.

    Attributes:
        t: Time of the last good sample [s].
        reason: Why it stopped.
        result: The partial :class:`~impedance_lab.simulation.Result`.
    """

    def __init__(self, t: float, reason: str, result=None) -> None:
        self.t = t
        self.reason = reason
        self.result = result
        super().__init__(f"simulation diverged at t = {t:.4f} s: {reason}")


class OutputExistsError(ImpedanceLabError):
    """An output folder (or file) that already holds earlier results; nothing is overwritten."""

    def __init__(self, path: str, what: str = "output folder") -> None:
        self.path = path
        import os

        if what == "output folder" and os.path.isfile(path):
            advice = "is a file, not a folder; choose another --out"
        elif what == "output folder":
            advice = "already exists and is not empty; choose another --out"
        else:
            advice = "already exists; choose another name"
        super().__init__(f"{what} {path} {advice} (outputs are never overwritten)")


class OutputError(ImpedanceLabError):
    """An output folder that cannot be created or written.

    Attributes:
        path: The folder asked for.
        reason: The operating system's words.
    """

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"cannot write output folder {path}: {reason}")


class VizUnavailable(ImpedanceLabError):
    """meshcat (the ``viz`` extra) is not installed."""

    def __init__(self, detail: str = "") -> None:
        extra = f" ({detail})" if detail else ""
        super().__init__(
            "3-D viewing needs the 'viz' extra: pip install 'impedance_lab[viz]'" + extra
        )


class ViewerError(ImpedanceLabError):
    """The 3-D viewer cannot draw (a mesh that cannot be read, a server that did not start)."""


class SweepError(ImpedanceLabError):
    """A sweep file, one of its cells, or its folder, that cannot run."""


class SweepTooLarge(SweepError):
    """A sweep of more cells than ``--max-cells`` allows (refused before any cell is built).

    Attributes:
        cells: How many cells the sweep has (counted from its lists' lengths).
        limit: The ``--max-cells`` in force.
        estimate_s: Estimated seconds of work on one core [s].
    """

    def __init__(self, cells: int, limit: int, estimate_s: float) -> None:
        self.cells, self.limit, self.estimate_s = cells, limit, estimate_s
        super().__init__(
            f"the sweep has {cells:,} cells, more than --max-cells {limit:,} "
            f"(about {_duration(estimate_s)} of work on one core); shrink its lists, or raise "
            "--max-cells to run it anyway"
        )


class SweepFolderDamaged(SweepError):
    """A sweep folder whose ``sweep.yaml`` cannot be read: the sweep cannot be resumed there.

    Attributes:
        path: The damaged file.
        reason: What is wrong with it.
    """

    def __init__(self, path: str, reason: str) -> None:
        self.path, self.reason = path, reason
        super().__init__(
            f"{path} is damaged ({reason}); delete it to resume the sweep there (its cells/ are "
            "kept), or choose another --out"
        )


class SweepBusy(SweepError):
    """Another sweep is running into the same folder (it holds the folder's lock file).

    Attributes:
        path: The sweep folder.
        pid: The process holding the lock, when known.
    """

    def __init__(self, path: str, pid: int | None) -> None:
        self.path, self.pid = path, pid
        who = f" (process {pid})" if pid else ""
        super().__init__(
            f"{path} is in use by another sweep{who}; wait for it to end, or choose another --out"
        )


class SchedulerError(SweepError):
    """A Dask scheduler address that is malformed, or that does not answer as a scheduler.

    Attributes:
        address: The address given.
        source: Where it came from (``--scheduler`` or ``DASK_SCHEDULER_ADDRESS``).
        reason: What went wrong.
    """

    def __init__(self, address: str, source: str, reason: str) -> None:
        self.address, self.source, self.reason = address, source, reason
        super().__init__(f"{source} {address!r}: {reason}")


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 2 * 3600:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:,.0f} days"


class Terminated(SystemExit):
    """The CLI's own exit on a signal (SIGTERM), code 128 + signum, raised by its handler
    wherever the program is (a user's plug-in's code included). Not an :class:`ImpedanceLabError`
    nor a plug-in's failure: the plug-in guard lets it through, the run unwinds (half-written
    outputs removed) and the CLI exits 143 with one line."""

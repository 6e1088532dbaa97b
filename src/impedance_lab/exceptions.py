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
    "RobotNotFound",
    "ShapeError",
    "SimulationDiverged",
    "SingularConfiguration",
    "TaskSpaceError",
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


class ConfigError(ImpedanceLabError):
    """An experiment configuration that cannot be used.

    Attributes:
        problems: ``(dotted_key, message)`` pairs, one per problem found.
        source: The file the configuration came from, if any.
    """

    def __init__(self, problems: Sequence[tuple[str, str]], source: str | None = None) -> None:
        self.problems = list(problems)
        self.source = source
        where = f" in {source}" if source else ""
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

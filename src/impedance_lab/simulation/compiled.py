"""The compiled engine: the loop of :mod:`.simulator` run in C++ over Pinocchio.

:func:`~impedance_lab.simulation.simulator.simulate` (the Python engine) is the readable,
executable specification; ``impedance_lab._engine`` (sources in ``impedance_lab/_core``, bound
with nanobind) runs the same closed loop, step for step, composed of C++ parts:

* every part of an experiment says how it compiles: its optional ``to_compiled(ctx)`` returns
  its C++ object (a controller law, a sensor or actuator stage, the contact law, the joint
  friction, the plant, the outer loop, the robot as Pinocchio's own model, field by field) or, for
  a profile of time (x_d(t), f_d(t), K_e(t)), its table at the samples and RK4 stage times;
* this module asks each part for that and nothing else: it imports no concrete plug-in, reads
  no private state and tests no names. A part without ``to_compiled`` sends the run to the
  Python engine, and :func:`unsupported_reason` says which part;
* a Python controller runs inside the compiled plant too: the base
  :class:`~impedance_lab.controllers.controller.Controller`'s ``to_compiled`` hosts its
  ``compute`` in a subclass of the bound C++ ``Controller`` (a nanobind trampoline).

Everything is validated before it reaches C++ (shapes, finiteness), here and in the bound
constructors: the C++ side never sees input it could crash on.
"""

from __future__ import annotations

import time
from functools import cache
from types import ModuleType
from typing import Any

import numpy as np

from ..exceptions import EngineInputError, NotCompilable
from ..plugin_guard import LOOP_CLOCK
from ..robot.model import RobotModel
from .context import NO_TO_COMPILED, CompileContext, compile_part
from .experiment import Experiment
from .log import RunLog, build_result
from .result import Result
from .stop import Stop, StopKind

__all__ = [
    "NO_TO_COMPILED",
    "CompileContext",
    "NotCompilable",
    "Prepared",
    "compile_part",
    "engine_module",
    "prepare",
    "robot_spec",
    "simulate_compiled",
    "unsupported_reason",
]

# The signals the compiled loop logs, by their Result names.
_LOGGED = ("q", "dq", "tau", "x", "dx", "x_t", "dx_t", "f_measured", "f_e")


@cache
def _load() -> tuple[ModuleType | None, str]:
    import pinocchio

    try:
        from .. import _engine
    except ImportError as exc:
        return None, f"the compiled engine is not built or does not load ({exc})"
    if _engine.PINOCCHIO_VERSION != pinocchio.__version__:
        return None, (
            f"the compiled engine was built against pin {_engine.PINOCCHIO_VERSION}, this "
            f"environment has pin {pinocchio.__version__}; reinstall impedance_lab"
        )
    return _engine, ""


def engine_module() -> ModuleType | None:
    """The extension module ``impedance_lab._engine``, or None when it is not usable here."""
    return _load()[0]


def robot_spec(robot: RobotModel) -> Any:
    """The ``_engine.robot.RobotSpec`` of ``robot``: its Pinocchio model field by field
    (every joint type, placement, inertia [kg, m, kg·m²], armature, limit, frame and gravity
    [m/s²], exactly), its tool frame and its task rows."""
    module = engine_module()
    assert module is not None
    return robot.compiled_spec(module)


def _as_list(compiled: Any) -> list:
    """A stage chain compiles to a list of stages; a single stage to itself."""
    return list(compiled) if isinstance(compiled, (list, tuple)) else [compiled]


def _limits(ctx: CompileContext) -> Any:
    exp = ctx.experiment
    lim = ctx.engine.loop.Limits()
    limits = exp.limits
    lim.max_joint_speed, lim.max_torque = limits.max_joint_speed, limits.max_torque
    lim.min_singular_value = limits.min_singular_value
    lower, upper = exp.plant.robot.position_limits  # per coordinate of q, (nq,)
    limited = exp.plant.robot.bounded_coordinates  # continuous joints never bind
    lim.check_joint_limits = bool(limits.joint_limits and limited.any())
    lim.lower, lim.upper = np.nan_to_num(lower), np.nan_to_num(upper)
    lim.limited = limited.astype(np.int32)
    return lim


def _tables(ctx: CompileContext) -> Any:
    exp = ctx.experiment
    n, N1 = exp.controller_robot.n_task, ctx.samples
    desired = compile_part(exp.position_profile, ctx, "task.position")
    tables = ctx.engine.loop.Tables()
    tables.x_d = ctx.finite(desired.position, (N1, n), "task.position")
    tables.dx_d = ctx.finite(desired.velocity, (N1, n), "task.position")
    tables.ddx_d = ctx.finite(desired.acceleration, (N1, n), "task.position")
    tables.f_d = ctx.finite(compile_part(exp.force_profile, ctx, "task.force"), (N1,), "task.force")
    tables.push_direction = ctx.finite(exp.push_direction, (n,), "push_direction")
    return tables


def _initial_state(ctx: CompileContext, loop: Any) -> None:
    exp, robot = ctx.experiment, ctx.experiment.controller_robot
    loop.q0 = ctx.finite(exp.q0, (robot.nq,), "q0 (initial_state.q)")
    loop.dq0 = ctx.finite(exp.dq0, (robot.nv,), "dq0 (initial_state.dq)")


class Prepared:
    """An experiment compiled into a ``_engine.loop.Loop``, ready to run once."""

    def __init__(self, ctx: CompileContext, loop: Any, build_seconds: float) -> None:
        self.ctx, self.loop, self.build_seconds = ctx, loop, build_seconds

    def run(self) -> Result:
        """Run the compiled loop; the same :class:`Result` as the Python engine."""
        start = time.perf_counter()
        with LOOP_CLOCK.running(by_time=True):  # a hosted Python part publishes the period
            log = self.ctx.engine.loop.simulate(self.loop)
        sim_wall = self.build_seconds + time.perf_counter() - start
        self.ctx.run_finished()
        return build_result(
            self.ctx.experiment, _run_log(self.ctx, self.loop, log, sim_wall), "compiled"
        )


def prepare(exp: Experiment, observer=None) -> Prepared | str:
    """``exp`` compiled, or why it cannot be (one phrase naming the part).

    Raises:
        EngineInputError: A tabulated profile, the initial state or a gain is not finite or
            has the wrong shape (the message names it).
    """
    module, why = _load()
    if module is None:
        return why
    if observer is not None:
        return "a live observer is called from the Python loop"
    start = time.perf_counter()
    ctx = CompileContext(module, exp)
    try:
        loop = module.loop.Loop()
        loop.steps, loop.dt = ctx.steps, ctx.dt
        _initial_state(ctx, loop)
        loop.plant = compile_part(exp.plant, ctx, "plant")
        loop.robot = ctx.robot(exp.controller_robot)
        loop.sensor = _as_list(compile_part(exp.sensor, ctx, "sensor"))
        loop.outer = compile_part(exp.outer_loop, ctx, "outer loop")
        loop.controller = compile_part(exp.controller, ctx, "controller")
        actuator = exp.actuator
        loop.actuator = (
            [] if actuator is None else _as_list(compile_part(actuator, ctx, "actuator"))
        )
        loop.tables = ctx.cached("tables", lambda: _tables(ctx))
        loop.limits = ctx.cached("limits", lambda: _limits(ctx))
    except NotCompilable as exc:
        return str(exc)
    except ValueError as exc:  # a bound constructor refused a size: a part Python must run
        if isinstance(exc, EngineInputError):
            raise
        return f"a part does not fit the compiled engine ({exc})"
    return Prepared(ctx, loop, time.perf_counter() - start)


def unsupported_reason(exp: Experiment, observer=None) -> str | None:
    """Why ``exp`` cannot run on the compiled engine, in one phrase (None: it can)."""
    prepared = prepare(exp, observer)
    return prepared if isinstance(prepared, str) else None


def simulate_compiled(exp: Experiment) -> Result:
    """Run ``exp`` on the compiled engine; the same :class:`Result` as the Python engine.

    Raises:
        RuntimeError: A part of ``exp`` has no ``to_compiled`` (see :func:`unsupported_reason`,
            which callers check first).
        EngineInputError: A tabulated profile, the initial state or a gain is not finite or
            has the wrong shape (the message names it).
    """
    prepared = prepare(exp)
    if isinstance(prepared, str):
        raise RuntimeError(f"the compiled engine cannot run this experiment: {prepared}")
    return prepared.run()


def _stop(ctx: CompileContext, log: Any) -> Stop:
    """The compiled loop's stop record as the Python engine's :class:`Stop`."""
    s = log.stop
    kind = StopKind[s.kind.name]
    q = np.array(s.q) if len(s.q) else None
    value = float(s.value)
    if kind is StopKind.singular and q is not None:
        # σ_min as the Python engine computes it (LAPACK's SVD of the same J): near a
        # singularity it is round-off, which two SVD codes round differently.
        jac = ctx.experiment.controller_robot.task_jacobian(q)
        value = float(np.linalg.svd(jac, compute_uv=False)[-1])
    joint = int(s.joint) if s.joint >= 0 else None
    if kind is StopKind.joint_limit and joint is not None:  # the loop names a coordinate of q
        joint = ctx.experiment.plant.robot.joint_of_coordinate(joint)
    return Stop(kind, float(s.t), joint, value, q)


def _run_log(ctx: CompileContext, loop: Any, log: Any, sim_wall: float) -> RunLog:
    """The compiled loop's ``Log`` and tables as the engines' one :class:`RunLog`."""
    exp = ctx.experiment
    K, tables, wall = log.last + 1, loop.tables, exp.plant.wall  # samples 0 … last are kept
    stiffness = (
        np.asarray(wall.stiffness.sample(ctx.sample_times[:K]), float)
        if wall is not None
        else np.full(K, np.nan)
    )
    return RunLog(
        **{key: np.asarray(getattr(log, key)) for key in _LOGGED},
        x_d=np.asarray(tables.x_d),
        dx_d=np.asarray(tables.dx_d),
        f_d=np.asarray(tables.f_d),
        stiffness=stiffness,
        controller_seconds=np.asarray(log.controller_seconds),
        states=np.asarray(log.states),
        state_names=list(exp.controller.state_norms()) if K > 0 else [],
        tau_applied=np.asarray(log.tau_applied) if exp.actuator is not None else None,
        f_friction=np.asarray(log.f_friction) if len(log.f_friction) else None,
        push=np.asarray(log.push) if len(log.push) else None,
        last=K - 1,
        stop=_stop(ctx, log),
        wall_seconds=sim_wall,
    )

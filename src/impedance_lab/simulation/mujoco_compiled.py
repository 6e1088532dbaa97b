"""MuJoCo's plant on the compiled engine: :class:`~.mujoco_plant.MujocoPlant` as the C++
``_engine.loop.MujocoPlant`` stage (docs/plants.md, "On the compiled engine").

The stage makes the Python plant's MuJoCo calls (``mj_forward``, ``mj_jacSite``,
``mj_contactForce``, ``mj_step``) in the same order with the same arithmetic, so that fed
the same states and torques the two agree bit for bit (``tests/test_mujoco_compiled.py``).
It runs on copies of the plant's model and data made here (each compiled run its own, so the
cells of a sweep group, which share one plant, may run at once). What the Python plant
computes in Python each period is tabulated here by its own expressions: the matched
``solref`` from K_e(t_k) (eq. 24) and the plane's place at every sample t_k = k T_s, the
disturbances' wrenches at every MuJoCo step's start t_k + i h.

The engine does not link against MuJoCo: it is compiled with MuJoCo's headers (when the build
environment has the mujoco package) and takes MuJoCo's functions, at run time, from the
library this process's ``mujoco`` loaded (:func:`mujoco_library`).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import NotCompilable
from .mujoco_model import TOOL_RADIUS

if TYPE_CHECKING:
    from .context import CompileContext
    from .mujoco_plant import MujocoPlant

__all__ = ["compile_plant", "mujoco_library"]

PART = "plant MujocoPlant"


def mujoco_library(mujoco: Any) -> str | None:
    """The path of the libmujoco shared library in the mujoco package's folder (the one its
    Python module loaded), or None."""
    folder = Path(mujoco.__file__).parent
    found = sorted(
        p
        for p in folder.iterdir()
        if p.name.startswith("libmujoco.") and (".so" in p.name or p.suffix == ".dylib")
    )
    return str(found[-1]) if found else None


def _check_engine(loop: Any, mujoco: Any) -> str:
    """The libmujoco path; NotCompilable when the engine cannot call this MuJoCo."""
    if not hasattr(loop, "mujoco_header_version"):
        raise NotCompilable(PART, "the compiled engine predates MuJoCo's compiled plant")
    header = loop.mujoco_header_version()
    if header == 0:
        raise NotCompilable(
            PART,
            "the compiled engine was built without MuJoCo's headers (no mujoco package in "
            "its build environment)",
        )
    if header != mujoco.mj_version():
        built = f"{header // 1_000_000}.{header // 1000 % 1000}.{header % 1000}"
        raise NotCompilable(
            PART,
            f"the compiled engine was built with MuJoCo {built}'s headers, this environment "
            f"has MuJoCo {mujoco.__version__}; reinstall impedance_lab",
        )
    library = mujoco_library(mujoco)
    if library is None:
        raise NotCompilable(PART, f"MuJoCo's library is not in {Path(mujoco.__file__).parent}")
    return library


def _contact_tables(plant: MujocoPlant, o: Any, times: list[float]) -> None:
    """The wall's settings per sample, by :meth:`MujocoPlant._set_contact`'s expressions."""
    wall, n = plant.wall, len(times)
    o.plane = plant._plane
    if plant.options.contact == "matched":
        o.matched = True
        o.stiffness = np.array([-wall.stiffness(t) * plant._scale for t in times], float)
        o.damping = -wall.damping * plant._scale
    if plant._moving_plane:  # a plane: its constant normal, its place once a period
        o.fixed_normal, o.normal = True, plant._normal
        shifts = np.array([wall.retreat(t)[0] for t in times], float)  # [m]
        # elementwise, the same operations as (offset − shift − radius)·n per period
        o.plane_pos = ((wall.offset - shifts - TOOL_RADIUS)[:, None] * plant._normal).reshape(n, 3)
    else:  # a curved surface: n(p) from its compiled law
        o.fixed_normal = False


def _push_table(plant: MujocoPlant, o: Any, times: list[float], dt: float) -> None:
    """The disturbed bodies' wrenches at every MuJoCo step's start t_k + i h, by
    :meth:`MujocoPlant._push`'s expression, ((N + 1)·substeps, 6·bodies)."""
    h = dt / plant.substeps
    o.push_bodies = np.array([body for body, _ in plant._pushes], np.int32)
    rows = [
        np.concatenate([plant._total(group, t + i * h) for _, group in plant._pushes])
        for t in times
        for i in range(plant.substeps)
    ]
    o.pushes = np.array(rows, float)


def compile_plant(plant: MujocoPlant, ctx: CompileContext) -> Any:
    """The ``_engine.loop.MujocoPlant`` of ``plant`` (see the module).

    Raises:
        NotCompilable: The engine was built without MuJoCo's headers, or with another MuJoCo
            version's, or MuJoCo's library file is not found.
    """
    mj, loop = plant._mj, ctx.engine.loop
    library = _check_engine(loop, mj)
    model = copy.copy(plant.model)  # mj_copyModel: the run writes solref, geom_pos, timestep
    data = mj.MjData(model)
    mj.mj_copyData(data, model, plant.data)
    o = loop.MujocoPlantOptions()
    o.library, o.model, o.data = library, model._address, data._address
    o.qpos = data.qpos.__array_interface__["data"][0]
    o.substeps, o.dt, o.site = plant.substeps, ctx.dt, plant._site
    o.coord_q = np.array([i for i, _ in plant._coords], np.int32)
    o.coord_nq = np.array([m for _, m in plant._coords], np.int32)
    times = [k * ctx.dt for k in range(ctx.steps + 1)]  # t_k, as the Python loop computes it
    if plant.wall is not None:
        _contact_tables(plant, o, times)
    if plant._pushes:
        _push_table(plant, o, times, ctx.dt)
    contact = None if plant.wall is None else ctx.compile(plant.wall, "wall")
    return loop.MujocoPlant(ctx.robot(plant.robot), contact, o, (model, data))

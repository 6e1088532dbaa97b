"""The plant ``simulation.plant`` names, built: Pinocchio's :class:`~.plant.Plant` or MuJoCo's
:class:`~.mujoco_plant.MujocoPlant` (docs/plants.md). Apart from both plant modules, so that
neither imports the other."""

from __future__ import annotations

from typing import Any

from ..exceptions import ConfigError, ImpedanceLabError
from .mujoco_setup import MujocoOptions, MujocoUnavailable, import_mujoco, unsupported
from .plant import Plant

__all__ = ["make_plant"]


def make_plant(sim: Any, robot, wall, joint_friction, disturbances, source=None):
    """The plant ``simulation.plant`` names: Pinocchio's :class:`Plant` or a
    :class:`MujocoPlant`; a :class:`~impedance_lab.exceptions.ConfigError` naming the key for
    what MuJoCo's plant cannot take, or when mujoco is not installed."""
    if sim.plant == "pinocchio":
        return Plant(robot, wall, sim.substeps, joint_friction, disturbances)
    problem = unsupported(wall, joint_friction)
    if problem is not None:
        raise ConfigError([(problem[0], f"with simulation.plant: mujoco, {problem[1]}")], source)
    try:
        import_mujoco()
    except MujocoUnavailable:
        raise ConfigError(
            [
                (
                    "simulation.plant",
                    "mujoco needs the mujoco package: pip install 'impedance_lab[mujoco]'",
                )
            ],
            source,
        ) from None
    from .mujoco_plant import MujocoPlant

    o = sim.mujoco
    solref = None if o.solref is None else tuple(o.solref)
    solimp = None if o.solimp is None else tuple(o.solimp)
    options = MujocoOptions(o.contact, o.integrator, solref, solimp, o.meshes)
    try:
        return MujocoPlant(robot, wall, sim.substeps, joint_friction, options, disturbances)
    except ImpedanceLabError as exc:
        raise ConfigError(
            [("simulation.plant", str(exc).removeprefix("simulation.plant: "))], source
        ) from None

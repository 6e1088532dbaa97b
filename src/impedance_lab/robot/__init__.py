"""Robot models over Pinocchio: kinematics, dynamics, regressors, parameter sets, IK."""

from .ik import IKSolution, UnreachableTarget, planar_2link_ik, solve_ik
from .loading import stock_robot_names, stock_robot_urdf
from .model import TASK_AXES, RobotModel, TaskKinematics, ToolPose
from .parameters import BaseParameterization, PaperParameterization, Parameterization

__all__ = [
    "TASK_AXES",
    "BaseParameterization",
    "IKSolution",
    "PaperParameterization",
    "Parameterization",
    "RobotModel",
    "TaskKinematics",
    "ToolPose",
    "UnreachableTarget",
    "planar_2link_ik",
    "solve_ik",
    "stock_robot_names",
    "stock_robot_urdf",
]

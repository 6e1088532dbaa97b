"""
The compiled closed loop of impedance_lab (C++ over Pinocchio): its robot, laws and loop, one submodule each; see impedance_lab.simulation.compiled.
"""

from impedance_lab._engine import (
    controllers as controllers,
    loop as loop,
    robot as robot,
    stages as stages
)


PINOCCHIO_VERSION: str = '4.1.0'

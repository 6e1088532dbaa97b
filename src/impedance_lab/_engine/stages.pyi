"""Sensor and actuator stages, the contact law and the joint forces."""

from typing import Annotated

import numpy
from numpy.typing import NDArray


class SensorStage:
    """One stage of the force sensor."""

    def reset(self) -> None: ...

    def state(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """Its memory, as its Python twin's state()."""

    def set_state(self, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> None: ...

    def measure(self, k: int, f: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

class GaussianNoiseOptions:
    def __init__(self) -> None: ...

    @property
    def noise(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @noise.setter
    def noise(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def active(self) -> bool: ...

    @active.setter
    def active(self, arg: bool, /) -> None: ...

class GaussianNoise(SensorStage):
    """gaussian.py"""

    def __init__(self, options: GaussianNoiseOptions) -> None: ...

class BiasOptions:
    def __init__(self) -> None: ...

    @property
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class Bias(SensorStage):
    """bias.py"""

    def __init__(self, options: BiasOptions) -> None: ...

class LowPassOptions:
    def __init__(self) -> None: ...

    @property
    def a(self) -> float: ...

    @a.setter
    def a(self, arg: float, /) -> None: ...

class LowPass(SensorStage):
    """lowpass.py"""

    def __init__(self, options: LowPassOptions) -> None: ...

class SensorDelayOptions:
    def __init__(self) -> None: ...

    @property
    def samples(self) -> int: ...

    @samples.setter
    def samples(self, arg: int, /) -> None: ...

class SensorDelay(SensorStage):
    """delay.py"""

    def __init__(self, options: SensorDelayOptions) -> None: ...

class DropoutOptions:
    def __init__(self) -> None: ...

    @property
    def probability(self) -> float: ...

    @probability.setter
    def probability(self, arg: float, /) -> None: ...

    @property
    def uniform(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @uniform.setter
    def uniform(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class Dropout(SensorStage):
    """dropout.py"""

    def __init__(self, options: DropoutOptions) -> None: ...

    @property
    def lost(self) -> int:
        """readings lost after the first, in the last run"""

class QuantizationOptions:
    def __init__(self) -> None: ...

    @property
    def step(self) -> float: ...

    @step.setter
    def step(self, arg: float, /) -> None: ...

class Quantization(SensorStage):
    """quantization.py"""

    def __init__(self, options: QuantizationOptions) -> None: ...

class SensorSaturationOptions:
    def __init__(self) -> None: ...

    @property
    def limit(self) -> float: ...

    @limit.setter
    def limit(self, arg: float, /) -> None: ...

class SensorSaturation(SensorStage):
    """saturation.py"""

    def __init__(self, options: SensorSaturationOptions) -> None: ...

class ActuatorStage:
    """One stage between τ and the plant."""

    def reset(self) -> None: ...

    def state(self, nv: int) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """
        Its memory (a held torque of nv entries), as its Python twin's state().
        """

    def set_state(self, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], nv: int) -> None: ...

    def apply(self, tau: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

class TorqueSaturationOptions:
    def __init__(self) -> None: ...

    @property
    def limit(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @limit.setter
    def limit(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class TorqueSaturation(ActuatorStage):
    """actuators/saturation.py"""

    def __init__(self, options: TorqueSaturationOptions) -> None: ...

class RateLimitOptions:
    def __init__(self) -> None: ...

    @property
    def rate(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @rate.setter
    def rate(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dt(self) -> float: ...

    @dt.setter
    def dt(self, arg: float, /) -> None: ...

class RateLimit(ActuatorStage):
    """rate_limit.py"""

    def __init__(self, options: RateLimitOptions) -> None: ...

class CommandDelayOptions:
    def __init__(self) -> None: ...

    @property
    def samples(self) -> int: ...

    @samples.setter
    def samples(self, arg: int, /) -> None: ...

class CommandDelay(ActuatorStage):
    """actuators/delay.py"""

    def __init__(self, options: CommandDelayOptions) -> None: ...

class ContactForce:
    """A contact law's force (world axes, [N])."""

    @property
    def normal(self) -> float: ...

    @normal.setter
    def normal(self, arg: float, /) -> None: ...

    @property
    def on_robot(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @on_robot.setter
    def on_robot(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def friction(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @friction.setter
    def friction(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class ContactLaw:
    """The force between the tool and the environment."""

    def at_sample(self, k: int) -> None: ...

    def force(self, p: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], v: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]) -> ContactForce: ...

    def normal_at(self, p: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    def turning(self) -> bool: ...

class PlaneWallOptions:
    def __init__(self) -> None: ...

    @property
    def normal(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @normal.setter
    def normal(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def offset(self) -> float: ...

    @offset.setter
    def offset(self, arg: float, /) -> None: ...

    @property
    def damping(self) -> float: ...

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def stiffness_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @stiffness_sample.setter
    def stiffness_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def stiffness_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @stiffness_stage.setter
    def stiffness_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def plain(self) -> bool: ...

    @plain.setter
    def plain(self, arg: bool, /) -> None: ...

    @property
    def point(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @point.setter
    def point(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def friction(self) -> float: ...

    @friction.setter
    def friction(self, arg: float, /) -> None: ...

    @property
    def slip_speed(self) -> float: ...

    @slip_speed.setter
    def slip_speed(self, arg: float, /) -> None: ...

    @property
    def feature_along(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @feature_along.setter
    def feature_along(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def feature_start(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @feature_start.setter
    def feature_start(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def feature_end(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @feature_end.setter
    def feature_end(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def feature_depth(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @feature_depth.setter
    def feature_depth(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def retreat_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @retreat_sample.setter
    def retreat_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def retreat_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @retreat_stage.setter
    def retreat_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class PlaneWall(ContactLaw):
    """environment/wall.py"""

    def __init__(self, options: PlaneWallOptions) -> None: ...

class CurvedContactOptions:
    @property
    def damping(self) -> float: ...

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def stiffness_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @stiffness_sample.setter
    def stiffness_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def stiffness_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @stiffness_stage.setter
    def stiffness_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def friction(self) -> float: ...

    @friction.setter
    def friction(self, arg: float, /) -> None: ...

    @property
    def slip_speed(self) -> float: ...

    @slip_speed.setter
    def slip_speed(self, arg: float, /) -> None: ...

class CurvedContact(ContactLaw):
    """A contact law along n(p)."""

    def signed_distance(self, p: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]) -> float: ...

class SphereContactOptions(CurvedContactOptions):
    def __init__(self) -> None: ...

    @property
    def center(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @center.setter
    def center(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def radius(self) -> float: ...

    @radius.setter
    def radius(self, arg: float, /) -> None: ...

class SphereContact(CurvedContact):
    """environment/surfaces/sphere.py"""

    def __init__(self, options: SphereContactOptions) -> None: ...

class CylinderContactOptions(CurvedContactOptions):
    def __init__(self) -> None: ...

    @property
    def point(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @point.setter
    def point(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def axis(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @axis.setter
    def axis(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def radius(self) -> float: ...

    @radius.setter
    def radius(self, arg: float, /) -> None: ...

    @property
    def side(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @side.setter
    def side(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class CylinderContact(CurvedContact):
    """environment/surfaces/cylinder.py"""

    def __init__(self, options: CylinderContactOptions) -> None: ...

class JointForce:
    """A joint torque besides the command."""

class JointFrictionOptions:
    def __init__(self) -> None: ...

    @property
    def viscous(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @viscous.setter
    def viscous(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def coulomb(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @coulomb.setter
    def coulomb(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def slip_speed(self) -> float: ...

    @slip_speed.setter
    def slip_speed(self, arg: float, /) -> None: ...

class JointFriction(JointForce):
    """simulation/plant.py"""

    def __init__(self, options: JointFrictionOptions) -> None: ...

class WrenchProfile:
    """A force or torque of time, world axes."""

    def value(self, t: float, row: int, j: int) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

class ConstantWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class ConstantWrench(WrenchProfile):
    """environment/disturbances/constant.py"""

    def __init__(self, options: ConstantWrenchOptions) -> None: ...

class SineWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def amplitude(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @amplitude.setter
    def amplitude(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def omega(self) -> float: ...

    @omega.setter
    def omega(self, arg: float, /) -> None: ...

    @property
    def phase(self) -> float: ...

    @phase.setter
    def phase(self, arg: float, /) -> None: ...

    @property
    def start(self) -> float: ...

    @start.setter
    def start(self, arg: float, /) -> None: ...

class SineWrench(WrenchProfile):
    """environment/disturbances/sine.py"""

    def __init__(self, options: SineWrenchOptions) -> None: ...

class StepWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def start(self) -> float: ...

    @start.setter
    def start(self, arg: float, /) -> None: ...

    @property
    def end(self) -> float: ...

    @end.setter
    def end(self, arg: float, /) -> None: ...

class StepWrench(WrenchProfile):
    """environment/disturbances/step.py"""

    def __init__(self, options: StepWrenchOptions) -> None: ...

class TableWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def times(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @times.setter
    def times(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def values(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @values.setter
    def values(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class TableWrench(WrenchProfile):
    """environment/disturbances/table.py"""

    def __init__(self, options: TableWrenchOptions) -> None: ...

class TabulatedWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @stage.setter
    def stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class TabulatedWrench(WrenchProfile):
    """environment/disturbances/profile.py"""

    def __init__(self, options: TabulatedWrenchOptions) -> None: ...

class ExternalWrench:
    """A wrench on the plant besides the contact."""

class FrameWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def frame(self) -> int: ...

    @frame.setter
    def frame(self, arg: int, /) -> None: ...

    @property
    def force(self) -> WrenchProfile: ...

    @force.setter
    def force(self, arg: WrenchProfile, /) -> None: ...

    @property
    def torque(self) -> WrenchProfile: ...

    @torque.setter
    def torque(self, arg: WrenchProfile, /) -> None: ...

class FrameWrench(ExternalWrench):
    """environment/disturbances/wrench.py"""

    def __init__(self, options: FrameWrenchOptions) -> None: ...

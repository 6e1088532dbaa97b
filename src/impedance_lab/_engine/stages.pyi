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
    def noise(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """the noise drawn for each sample [N], world axes, (N + 1, 3)"""

    @noise.setter
    def noise(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def active(self) -> bool:
        """σ ≠ 0 (false: readings exact) [-]"""

    @active.setter
    def active(self, arg: bool, /) -> None: ...

class GaussianNoise(SensorStage):
    """gaussian.py"""

    def __init__(self, options: GaussianNoiseOptions) -> None: ...

class BiasOptions:
    def __init__(self) -> None: ...

    @property
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """b, added to every reading [N], world axes"""

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class Bias(SensorStage):
    """bias.py"""

    def __init__(self, options: BiasOptions) -> None: ...

class LowPassOptions:
    def __init__(self) -> None: ...

    @property
    def a(self) -> float:
        """a, the pole of y_k = a y_{k−1} + (1 − a) u_{k−1} [-]"""

    @a.setter
    def a(self, arg: float, /) -> None: ...

class LowPass(SensorStage):
    """lowpass.py"""

    def __init__(self, options: LowPassOptions) -> None: ...

class SensorDelayOptions:
    def __init__(self) -> None: ...

    @property
    def samples(self) -> int:
        """d, the delay in control periods [-]"""

    @samples.setter
    def samples(self, arg: int, /) -> None: ...

class SensorDelay(SensorStage):
    """delay.py"""

    def __init__(self, options: SensorDelayOptions) -> None: ...

class DropoutOptions:
    def __init__(self) -> None: ...

    @property
    def probability(self) -> float:
        """p, the probability of losing a reading (the last one read is held) [-]"""

    @probability.setter
    def probability(self, arg: float, /) -> None: ...

    @property
    def uniform(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the stage's uniform draws in [0, 1), one per sample [-], (N + 1,)"""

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
    def step(self) -> float:
        """q, the reading's resolution [N]"""

    @step.setter
    def step(self, arg: float, /) -> None: ...

class Quantization(SensorStage):
    """quantization.py"""

    def __init__(self, options: QuantizationOptions) -> None: ...

class SensorSaturationOptions:
    def __init__(self) -> None: ...

    @property
    def limit(self) -> float:
        """each axis is clamped to [−limit, limit] [N]"""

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
    def limit(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """τ_max, the largest |τ| per joint [N·m], (nv,)"""

    @limit.setter
    def limit(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class TorqueSaturation(ActuatorStage):
    """actuators/saturation.py"""

    def __init__(self, options: TorqueSaturationOptions) -> None: ...

class RateLimitOptions:
    def __init__(self) -> None: ...

    @property
    def rate(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """ρ, the largest |τ̇| per joint [N·m/s], (nv,)"""

    @rate.setter
    def rate(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dt(self) -> float:
        """the stage's period T_s [s]"""

    @dt.setter
    def dt(self, arg: float, /) -> None: ...

class RateLimit(ActuatorStage):
    """rate_limit.py"""

    def __init__(self, options: RateLimitOptions) -> None: ...

class CommandDelayOptions:
    def __init__(self) -> None: ...

    @property
    def samples(self) -> int:
        """d, the delay of τ in control periods [-]"""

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
    def normal(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """n, the outward unit normal [-], world axes"""

    @normal.setter
    def normal(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def offset(self) -> float:
        """n·point, the plane's offset along n [m]"""

    @offset.setter
    def offset(self, arg: float, /) -> None: ...

    @property
    def damping(self) -> float:
        """B_e of eq. 3 [N·s/m]"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def stiffness_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_e(k T_s) of eq. 3 at the samples [N/m], (N + 1,)"""

    @stiffness_sample.setter
    def stiffness_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def stiffness_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        K_e at each RK4 stage time t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)
        """

    @stiffness_stage.setter
    def stiffness_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def plain(self) -> bool:
        """fixed, flat and frictionless: eq. 3 exactly as printed [-]"""

    @plain.setter
    def plain(self, arg: bool, /) -> None: ...

    @property
    def point(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """a point of the plane [m], world axes"""

    @point.setter
    def point(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def friction(self) -> float:
        """μ, the Coulomb friction coefficient [-]"""

    @friction.setter
    def friction(self, arg: float, /) -> None: ...

    @property
    def slip_speed(self) -> float:
        """v_s of the regularized friction law [m/s]"""

    @slip_speed.setter
    def slip_speed(self, arg: float, /) -> None: ...

    @property
    def feature_along(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """each step's or gap's unit tangent [-], (F, 3)"""

    @feature_along.setter
    def feature_along(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def feature_start(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """where each feature's band starts along its tangent [m], (F,)"""

    @feature_start.setter
    def feature_start(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def feature_end(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """where each feature's band ends along its tangent [m], (F,)"""

    @feature_end.setter
    def feature_end(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def feature_depth(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """each feature's extra depth [m] (NaN: a gap, no surface), (F,)"""

    @feature_depth.setter
    def feature_depth(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def retreat_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        (r, ṙ), the plane's retreat at the samples [m, m/s], (N + 1, 2) (empty: fixed)
        """

    @retreat_sample.setter
    def retreat_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def retreat_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """(r, ṙ) at each RK4 stage time [m, m/s], (N·substeps, 6)"""

    @retreat_stage.setter
    def retreat_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class PlaneWall(ContactLaw):
    """environment/wall.py"""

    def __init__(self, options: PlaneWallOptions) -> None: ...

class CurvedContactOptions:
    @property
    def damping(self) -> float:
        """B_e of eq. 3 along the local normal [N·s/m]"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def stiffness_sample(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_e(k T_s) at the samples [N/m], (N + 1,)"""

    @stiffness_sample.setter
    def stiffness_sample(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def stiffness_stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        K_e at each RK4 stage time t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)
        """

    @stiffness_stage.setter
    def stiffness_stage(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def friction(self) -> float:
        """μ, the Coulomb friction coefficient [-]"""

    @friction.setter
    def friction(self, arg: float, /) -> None: ...

    @property
    def slip_speed(self) -> float:
        """v_s of the regularized friction law [m/s]"""

    @slip_speed.setter
    def slip_speed(self, arg: float, /) -> None: ...

class CurvedContact(ContactLaw):
    """A contact law along n(p)."""

    def signed_distance(self, p: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]) -> float: ...

class SphereContactOptions(CurvedContactOptions):
    def __init__(self) -> None: ...

    @property
    def center(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """c, the sphere's center [m], world axes"""

    @center.setter
    def center(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def radius(self) -> float:
        """R, its radius [m]"""

    @radius.setter
    def radius(self, arg: float, /) -> None: ...

class SphereContact(CurvedContact):
    """environment/surfaces/sphere.py"""

    def __init__(self, options: SphereContactOptions) -> None: ...

class CylinderContactOptions(CurvedContactOptions):
    def __init__(self) -> None: ...

    @property
    def point(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """a, a point of the axis [m], world axes"""

    @point.setter
    def point(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def axis(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """u, the axis' unit direction [-]"""

    @axis.setter
    def axis(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def radius(self) -> float:
        """R, the radius [m]"""

    @radius.setter
    def radius(self, arg: float, /) -> None: ...

    @property
    def side(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """a unit vector normal to u, the normal used on the axis itself [-]"""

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
    def viscous(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """b, the viscous friction per joint [N·m·s/rad], (nv,)"""

    @viscous.setter
    def viscous(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def coulomb(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """τ_c, the Coulomb friction per joint [N·m], (nv,)"""

    @coulomb.setter
    def coulomb(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def slip_speed(self) -> float:
        """ω_s of the regularized Coulomb law [rad/s]"""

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
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """the force [N] or torque [N·m], world axes"""

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

class ConstantWrench(WrenchProfile):
    """environment/disturbances/constant.py"""

    def __init__(self, options: ConstantWrenchOptions) -> None: ...

class SineWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def amplitude(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """a, the amplitude [N | N·m], world axes"""

    @amplitude.setter
    def amplitude(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def omega(self) -> float:
        """ω = 2π f, the angular frequency [rad/s]"""

    @omega.setter
    def omega(self, arg: float, /) -> None: ...

    @property
    def phase(self) -> float:
        """φ, the phase [rad]"""

    @phase.setter
    def phase(self, arg: float, /) -> None: ...

    @property
    def start(self) -> float:
        """t₀, when it starts [s] (zero before)"""

    @start.setter
    def start(self, arg: float, /) -> None: ...

class SineWrench(WrenchProfile):
    """environment/disturbances/sine.py"""

    def __init__(self, options: SineWrenchOptions) -> None: ...

class StepWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def value(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """the step's force [N] or torque [N·m], world axes"""

    @value.setter
    def value(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def start(self) -> float:
        """when it is switched on [s]"""

    @start.setter
    def start(self, arg: float, /) -> None: ...

    @property
    def end(self) -> float:
        """when it is switched off [s] (inf: never)"""

    @end.setter
    def end(self, arg: float, /) -> None: ...

class StepWrench(WrenchProfile):
    """environment/disturbances/step.py"""

    def __init__(self, options: StepWrenchOptions) -> None: ...

class TableWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def times(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the table's times, strictly increasing [s], (m,)"""

    @times.setter
    def times(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def values(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """the force [N] or torque [N·m] at those times, world axes, (m, 3)"""

    @values.setter
    def values(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class TableWrench(WrenchProfile):
    """environment/disturbances/table.py"""

    def __init__(self, options: TableWrenchOptions) -> None: ...

class TabulatedWrenchOptions:
    def __init__(self) -> None: ...

    @property
    def stage(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        the wrench at each RK4 stage time t_i, t_i + h/2, t_i + h, x y z each [N | N·m], (N·substeps, 9)
        """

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
    def frame(self) -> int:
        """the frame's index in the plant's model [-]"""

    @frame.setter
    def frame(self, arg: int, /) -> None: ...

    @property
    def force(self) -> WrenchProfile:
        """f(t) on the frame [N], world axes (None: zero)"""

    @force.setter
    def force(self, arg: WrenchProfile, /) -> None: ...

    @property
    def torque(self) -> WrenchProfile:
        """m(t) on the frame [N·m], world axes (None: zero)"""

    @torque.setter
    def torque(self, arg: WrenchProfile, /) -> None: ...

class FrameWrench(ExternalWrench):
    """environment/disturbances/wrench.py"""

    def __init__(self, options: FrameWrenchOptions) -> None: ...

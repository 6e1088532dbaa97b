"""The inner-loop controllers (controllers/*.py), one class per law."""

import enum
from typing import Annotated

import numpy
from numpy.typing import NDArray

import impedance_lab._engine.robot


class Sample:
    """signals.py Sample (SI units); J and dJ are the task J, J̇."""

    def __init__(self) -> None: ...

    @property
    def t(self) -> float: ...

    @t.setter
    def t(self, arg: float, /) -> None: ...

    @property
    def q(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @q.setter
    def q(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dq(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @dq.setter
    def dq(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @x.setter
    def x(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dx(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @dx.setter
    def dx(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def force(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @force.setter
    def force(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def J(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    @J.setter
    def J(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

    @property
    def dJ(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    @dJ.setter
    def dJ(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

    @property
    def tool_position(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]: ...

    @tool_position.setter
    def tool_position(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def tool_rotation(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3, 3), order='F')]: ...

    @tool_rotation.setter
    def tool_rotation(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3, 3), order='F')], /) -> None: ...

    @property
    def J6(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    @J6.setter
    def J6(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

class Target:
    """signals.py Target (SI units)."""

    def __init__(self) -> None: ...

    @property
    def x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @x.setter
    def x(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dx(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @dx.setter
    def dx(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def ddx(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @ddx.setter
    def ddx(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def x_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @x_d.setter
    def x_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dx_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @dx_d.setter
    def dx_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def ddx_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @ddx_d.setter
    def ddx_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def f_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @f_d.setter
    def f_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def selection(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    @selection.setter
    def selection(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

class NullSpace:
    """The posture task of a redundant arm."""

    def __init__(self) -> None: ...

    @property
    def active(self) -> bool:
        """
        whether the posture task acts (a redundant arm with null_space set) [-]
        """

    @active.setter
    def active(self, arg: bool, /) -> None: ...

    @property
    def posture(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """q₀, the posture the null space is pulled to [rad | m], (nq,)"""

    @posture.setter
    def posture(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def stiffness(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_n, the posture stiffness [N·m/rad], (nv,)"""

    @stiffness.setter
    def stiffness(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def damping(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """D_n, the posture damping [N·m·s/rad], (nv,)"""

    @damping.setter
    def damping(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class Parameterization:
    """W(q, q̇, q̇_r, q̈_r) p (eq. 16)."""

    @property
    def size(self) -> int: ...

class PaperParameterization(Parameterization):
    def __init__(self, map_inertial: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], map_gravity: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]) -> None: ...

class BaseParameterization(Parameterization):
    def __init__(self, columns: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]) -> None: ...

class Controller:
    """
    The inner-loop controller. Subclass it in Python (call super().__init__(robot, dt), define compute(sample, target) -> tau, optionally reset and states) and the compiled loop runs it; the sample and target it receives are views valid during the call only.
    """

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float) -> None: ...

    def reset(self, sample: Sample, target: Target) -> None: ...

    def compute(self, sample: Sample, target: Target) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    def states(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    def state(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """
        The law's memory between periods, as its Python twin's state() (same order).
        """

    def set_state(self, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> None: ...

    @property
    def robot(self) -> impedance_lab._engine.robot.Robot: ...

    @property
    def dt(self) -> float: ...

class Rule(enum.Enum):
    """
    The discretization rule of a discrete integral or adaptation law (controllers/rules.py).
    """

    forward = 0

    backward = 1

    trapezoid = 2

class DACOptions:
    def __init__(self) -> None: ...

    @property
    def K1(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """diag K₁ of eq. 10 [N·s/m], (n,)"""

    @K1.setter
    def K1(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def Lambda(self) -> float:
        """Λ of eqs. 8, 9 [1/s]"""

    @Lambda.setter
    def Lambda(self, arg: float, /) -> None: ...

    @property
    def alpha0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """α_i0 of eqs. 11–14, for (f_a, A, B, K_a) [1/s], (4,)"""

    @alpha0.setter
    def alpha0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def alpha1(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """α_i1 of eqs. 11–14, for (f_a, A, B, K_a) [1/m], (4,)"""

    @alpha1.setter
    def alpha1(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def beta(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """
        β_i of eqs. 11–14, for (f_a, A, B, K_a) [units making each update consistent], (4,)
        """

    @beta.setter
    def beta(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def f_a0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """f_a(0), the initial adaptive force of eq. 10 [N], (n,) (empty: zero)"""

    @f_a0.setter
    def f_a0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def A0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]:
        """A(0), the initial gain on ẍ_r in eq. 10 [kg], (n, n) (empty: zero)"""

    @A0.setter
    def A0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

    @property
    def B0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]:
        """B(0), the initial gain on ẋ_r in eq. 10 [N·s/m], (n, n) (empty: zero)"""

    @B0.setter
    def B0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

    @property
    def K_a0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]:
        """K_a(0), the initial gain on σ in eq. 10 [N·s/m], (n, n) (empty: zero)"""

    @K_a0.setter
    def K_a0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], /) -> None: ...

    @property
    def null_space(self) -> NullSpace:
        """the posture task of a redundant arm"""

    @null_space.setter
    def null_space(self, arg: NullSpace, /) -> None: ...

    @property
    def damping(self) -> float:
        """λ of the damped least squares J⁺ [m] (0: exact inverse)"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def adaptation_rule(self) -> Rule:
        """the discretization of eqs. 11–14 (Rule) [-]"""

    @adaptation_rule.setter
    def adaptation_rule(self, arg: Rule, /) -> None: ...

class DAC(Controller):
    """controllers/dac.py, eqs. 8–14."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: DACOptions) -> None: ...

class DampingSpace(enum.Enum):
    """Where K_D acts in eq. 22."""

    task = 0

    paper = 1

    joint = 2

class IACOptions:
    def __init__(self) -> None: ...

    @property
    def parameterization(self) -> Parameterization:
        """W(q, q̇, q̇_r, q̈_r) and its parameter order (eq. 16)"""

    @parameterization.setter
    def parameterization(self, arg: Parameterization, /) -> None: ...

    @property
    def K_D(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """
        diag K_D of eq. 22 [N·s/m] (per joint [N·m·s/rad] when kd_space is joint), (n,)
        """

    @K_D.setter
    def K_D(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def gamma_inv(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """Γ⁻¹, the inverse of diag Γ of eq. 23 [N·m·rad per unit of p²], (m,)"""

    @gamma_inv.setter
    def gamma_inv(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def p0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """p̂(0), the initial parameter estimate [units of p], (m,)"""

    @p0.setter
    def p0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def lambda1(self) -> float:
        """λ₁ of eqs. 20, 21 [1/s]"""

    @lambda1.setter
    def lambda1(self, arg: float, /) -> None: ...

    @property
    def lambda2(self) -> float:
        """λ₂ of eqs. 20, 21 [m/(N·s²) = 1/kg]"""

    @lambda2.setter
    def lambda2(self, arg: float, /) -> None: ...

    @property
    def adapt(self) -> bool:
        """false freezes p̂ (eq. 23 off) [-]"""

    @adapt.setter
    def adapt(self, arg: bool, /) -> None: ...

    @property
    def kd_space(self) -> DampingSpace:
        """where K_D acts in eq. 22 (DampingSpace) [-]"""

    @kd_space.setter
    def kd_space(self, arg: DampingSpace, /) -> None: ...

    @property
    def integral_scale(self) -> float:
        """multiplies λ₂ on ∫Δf in eq. 20 [-]"""

    @integral_scale.setter
    def integral_scale(self, arg: float, /) -> None: ...

    @property
    def integral_leak(self) -> float:
        """leak rate of ∫Δf [1/s] (0: none)"""

    @integral_leak.setter
    def integral_leak(self, arg: float, /) -> None: ...

    @property
    def integral_hold_below(self) -> float:
        """∫Δf is held while |S f| ≤ this [N] (0: never held)"""

    @integral_hold_below.setter
    def integral_hold_below(self, arg: float, /) -> None: ...

    @property
    def integral_rule(self) -> Rule:
        """the discretization of ∫Δf in eq. 20 (Rule) [-]"""

    @integral_rule.setter
    def integral_rule(self, arg: Rule, /) -> None: ...

    @property
    def adaptation_rule(self) -> Rule:
        """the discretization of p̂ in eq. 23 (Rule) [-]"""

    @adaptation_rule.setter
    def adaptation_rule(self, arg: Rule, /) -> None: ...

    @property
    def null_space(self) -> NullSpace:
        """the posture task of a redundant arm"""

    @null_space.setter
    def null_space(self, arg: NullSpace, /) -> None: ...

    @property
    def damping(self) -> float:
        """λ of the damped least squares J⁺ [m] (0: exact inverse)"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

class IAC(Controller):
    """controllers/iac.py, eqs. 15–23."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: IACOptions) -> None: ...

class BaselineOptions:
    def __init__(self) -> None: ...

    @property
    def Kp(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_p, the task stiffness per unit mass [1/s²], (n,)"""

    @Kp.setter
    def Kp(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def Kv(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_v, the task damping per unit mass [1/s], (n,)"""

    @Kv.setter
    def Kv(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def null_space(self) -> NullSpace:
        """the posture task of a redundant arm"""

    @null_space.setter
    def null_space(self, arg: NullSpace, /) -> None: ...

    @property
    def damping(self) -> float:
        """λ of the damped least squares J⁺ [m] (0: exact inverse)"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

class Baseline(Controller):
    """controllers/baseline.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: BaselineOptions) -> None: ...

class ImpedanceOptions:
    def __init__(self) -> None: ...

    @property
    def K(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K, the task stiffness per axis [N/m | N·m/rad], (n,)"""

    @K.setter
    def K(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def D(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """D, the task damping per axis [N·s/m | N·m·s/rad], (n,)"""

    @D.setter
    def D(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def coriolis(self) -> bool:
        """add the believed C(q, q̇) q̇ [-]"""

    @coriolis.setter
    def coriolis(self, arg: bool, /) -> None: ...

    @property
    def force_feedforward(self) -> bool:
        """add Jᵀ f_d [-]"""

    @force_feedforward.setter
    def force_feedforward(self, arg: bool, /) -> None: ...

class Impedance(Controller):
    """controllers/impedance.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: ImpedanceOptions) -> None: ...

class AdmittanceOptions:
    def __init__(self) -> None: ...

    @property
    def inner_bandwidth(self) -> float:
        """ω of the inner joint PD [rad/s]"""

    @inner_bandwidth.setter
    def inner_bandwidth(self, arg: float, /) -> None: ...

    @property
    def zoh(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        per axis, the exact step z_k = Φ z_{k−1} + Γ u of M ẍ_a + D ẋ_a + K x_a = u held over T_s, z = (x_a [m | rad], ẋ_a [m/s | rad/s]), u = f_d − f_e [N]: (Φ₀₀, Φ₀₁, Φ₁₀, Φ₁₁, Γ₀, Γ₁), (n, 6)
        """

    @zoh.setter
    def zoh(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def ik_gain(self) -> float:
        """k_ik, the gain of the inverse kinematics of x_r [1/s]"""

    @ik_gain.setter
    def ik_gain(self, arg: float, /) -> None: ...

    @property
    def integral_rule(self) -> Rule:
        """the force held over each period (Rule) [-]"""

    @integral_rule.setter
    def integral_rule(self, arg: Rule, /) -> None: ...

class Admittance(Controller):
    """controllers/admittance.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: AdmittanceOptions) -> None: ...

class ParallelOptions:
    def __init__(self) -> None: ...

    @property
    def Kp(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_p, the position stiffness per unit mass [1/s²], (n,)"""

    @Kp.setter
    def Kp(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def Kd(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_d, the position damping per unit mass [1/s], (n,)"""

    @Kd.setter
    def Kd(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def KF(self) -> float:
        """K_F, the force error's proportional compliance [m/N]"""

    @KF.setter
    def KF(self, arg: float, /) -> None: ...

    @property
    def KI(self) -> float:
        """K_I, the force error's integral compliance [m/(N·s)]"""

    @KI.setter
    def KI(self, arg: float, /) -> None: ...

    @property
    def integral_rule(self) -> Rule:
        """the discretization of ∫Δf (Rule) [-]"""

    @integral_rule.setter
    def integral_rule(self, arg: Rule, /) -> None: ...

class Parallel(Controller):
    """controllers/parallel.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: ParallelOptions) -> None: ...

class HybridOptions:
    def __init__(self) -> None: ...

    @property
    def Kp(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_P, the position gain per unit mass [1/s²], (n,)"""

    @Kp.setter
    def Kp(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def Kd(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K_D, the position damping per unit mass [1/s], (n,)"""

    @Kd.setter
    def Kd(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def KF(self) -> float:
        """K_F, the force error's proportional gain [-]"""

    @KF.setter
    def KF(self, arg: float, /) -> None: ...

    @property
    def KI(self) -> float:
        """K_I, the force error's integral gain [1/s]"""

    @KI.setter
    def KI(self, arg: float, /) -> None: ...

    @property
    def Kv(self) -> float:
        """K_v, the active damping along the force direction [1/s]"""

    @Kv.setter
    def Kv(self, arg: float, /) -> None: ...

    @property
    def integral_rule(self) -> Rule:
        """the discretization of ∫Δf (Rule) [-]"""

    @integral_rule.setter
    def integral_rule(self, arg: Rule, /) -> None: ...

class Hybrid(Controller):
    """controllers/hybrid.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: HybridOptions) -> None: ...

class SerajiColbertOptions:
    def __init__(self) -> None: ...

    @property
    def K(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """K, the task stiffness per axis [N/m], (n,)"""

    @K.setter
    def K(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def D(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """D, the task damping per axis [N·s/m], (n,)"""

    @D.setter
    def D(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def kp(self) -> float:
        """k_p, the force error's proportional compliance [m/N]"""

    @kp.setter
    def kp(self, arg: float, /) -> None: ...

    @property
    def ki(self) -> float:
        """k_i, the force error's integral compliance [m/(N·s)]"""

    @ki.setter
    def ki(self, arg: float, /) -> None: ...

    @property
    def integral_rule(self) -> Rule:
        """the discretization of ∫Δf (Rule) [-]"""

    @integral_rule.setter
    def integral_rule(self, arg: Rule, /) -> None: ...

class SerajiColbert(Controller):
    """controllers/seraji_colbert.py."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: SerajiColbertOptions) -> None: ...

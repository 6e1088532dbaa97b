"""Redundancy: generalized inverses of the task Jacobian and their null-space projectors.

For a task with fewer axes n than joints nv, J (n × nv) has a null space of dimension
nv − n; a joint posture acts there without moving the tool (to first order).

* Dynamically consistent (Khatib 1987), with the believed mass matrix M:

      J⁺ᴹ = M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹,   N = I − J⁺ᴹ J

  so J J⁺ᴹ = I, J N = 0, N² = N and J M⁻¹ Nᵀ = 0: a torque Nᵀ τ₀ produces no task
  acceleration at all.
* Moore–Penrose, for controllers with no model (the DAC): J⁺ = Jᵀ (J Jᵀ)⁻¹, N = I − J⁺ J
  (an orthogonal projector: no task *velocity* from q̇ in its range, but with M unknown a
  torque in it can still accelerate the task; the DAC's task loop corrects that).
* Damped least squares near singularities: (J M⁻¹ Jᵀ + λ² I)⁻¹ or (J Jᵀ + λ² I)⁻¹ in place
  of the inverse, with λ [m] (``simulation.singularity_damping``).

The time derivatives use Ṁ = C + Cᵀ (true for Pinocchio's Coriolis matrix):
d(M⁻¹)/dt = −M⁻¹ Ṁ M⁻¹, Λ̇ = −Λ Ȧ Λ with A = J M⁻¹ Jᵀ, and Ṅ = −(J̇⁺ J + J⁺ J̇).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["Projection", "dynamically_consistent", "moore_penrose"]


class Projection(NamedTuple):
    """A generalized inverse of J and its null-space projector, with time derivatives.

    Attributes:
        inverse: J⁺, shape (nv, n).
        null: N = I − J⁺ J, shape (nv, nv).
        inverse_dot: d(J⁺)/dt, shape (nv, n) (zeros when not computed).
        null_dot: dN/dt, shape (nv, nv) (zeros when not computed).
    """

    inverse: np.ndarray
    null: np.ndarray
    inverse_dot: np.ndarray
    null_dot: np.ndarray


def dynamically_consistent(
    J: np.ndarray,
    M: np.ndarray,
    J_dot: np.ndarray | None = None,
    M_dot: np.ndarray | None = None,
    damping: float = 0.0,
) -> Projection:
    """J⁺ᴹ = M⁻¹Jᵀ(J M⁻¹ Jᵀ + λ² I)⁻¹ and N = I − J⁺ᴹ J; with J̇ and Ṁ also their derivatives.

    Args:
        J: Task Jacobian, shape (n, nv).
        M: Mass matrix [kg·m²], shape (nv, nv).
        J_dot: J̇, shape (n, nv) (for the derivatives).
        M_dot: Ṁ = C + Cᵀ, shape (nv, nv) (for the derivatives).
        damping: λ of damped least squares [m] (0: the exact inverse).
    """
    n, nv = J.shape
    Minv = np.linalg.inv(M)
    A = J @ Minv @ J.T + damping**2 * np.eye(n)
    Lam = np.linalg.inv(A)  # Λ
    Jp = Minv @ J.T @ Lam
    N = np.eye(nv) - Jp @ J
    if J_dot is None or M_dot is None:
        zeros = np.zeros_like(Jp), np.zeros_like(N)
        return Projection(Jp, N, *zeros)
    dMinv = -Minv @ M_dot @ Minv
    dA = J_dot @ Minv @ J.T + J @ dMinv @ J.T + J @ Minv @ J_dot.T
    dLam = -Lam @ dA @ Lam
    dJp = dMinv @ J.T @ Lam + Minv @ J_dot.T @ Lam + Minv @ J.T @ dLam
    dN = -(dJp @ J + Jp @ J_dot)
    return Projection(Jp, N, dJp, dN)


def moore_penrose(J: np.ndarray, damping: float = 0.0) -> Projection:
    """J⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹ and N = I − J⁺ J (no derivatives)."""
    n, nv = J.shape
    Jp = J.T @ np.linalg.inv(J @ J.T + damping**2 * np.eye(n))
    N = np.eye(nv) - Jp @ J
    return Projection(Jp, N, np.zeros_like(Jp), np.zeros_like(N))

// robot/redundancy.py: generalized inverses of J for redundant arms, and the null-space
// posture task (signals.py NullSpaceTask).
#pragma once

#include "impedance_lab/robot.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

// The posture a redundant arm holds in its null space: τ₀ = K_n (q₀ ⊖ q) − D_n q̇.
struct NullSpace {
  bool active = false;
  Vec posture;    // q₀, a configuration [rad], (nq,)
  Vec stiffness;  // K_n [N·m/rad], (nv,)
  Vec damping;    // D_n [N·m·s/rad], (nv,)
  // q₀ ⊖ q [rad], (nv,): q₀ − q for revolute/prismatic arms, pinocchio::difference otherwise.
  Vec offset(const Robot& robot, const Vec& q) const {
    return robot.configuration_difference(q, posture);
  }
  Vec torque(const Robot& robot, const Vec& q, const Vec& dq) const {  // τ₀ [N·m]
    return stiffness.cwiseProduct(offset(robot, q)) - damping.cwiseProduct(dq);
  }
};

// A generalized inverse of J, its null-space projector, and their time derivatives.
struct Projection {
  Mat inverse, null, inverse_dot, null_dot;
};

// J⁺ᴹ = M⁻¹Jᵀ(J M⁻¹ Jᵀ + λ² I)⁻¹, N = I − J⁺ᴹ J; with J̇ and Ṁ also their derivatives.
Projection dynamically_consistent(const Mat& J, const Mat& M, const Mat* J_dot, const Mat* M_dot,
                                  double damping);
// N = I − J⁺ J with J⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹.
Mat moore_penrose_null(const Mat& J, double damping);

}  // namespace impedance_lab

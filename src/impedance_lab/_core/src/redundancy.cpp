// robot/redundancy.py dynamically_consistent and moore_penrose.
#include "impedance_lab/redundancy.hpp"

#include <Eigen/LU>

namespace impedance_lab {

// With J̇ and Ṁ = C + Cᵀ: d(M⁻¹)/dt = −M⁻¹ Ṁ M⁻¹, Λ̇ = −Λ Ȧ Λ.
Projection dynamically_consistent(const Mat& J, const Mat& M, const Mat* J_dot, const Mat* M_dot,
                                  double damping) {
  const auto n = J.rows(), nv = J.cols();
  const Mat Minv = M.inverse();
  const Mat A = J * Minv * J.transpose() + damping * damping * Mat::Identity(n, n);
  const Mat Lam = A.inverse();  // Λ
  Projection P;
  P.inverse = Minv * J.transpose() * Lam;
  P.null = Mat::Identity(nv, nv) - P.inverse * J;
  if (J_dot == nullptr || M_dot == nullptr) return P;
  const Mat dMinv = -Minv * *M_dot * Minv;
  const Mat dA = *J_dot * Minv * J.transpose() + J * dMinv * J.transpose() +
                 J * Minv * J_dot->transpose();
  const Mat dLam = -Lam * dA * Lam;
  P.inverse_dot = dMinv * J.transpose() * Lam + Minv * J_dot->transpose() * Lam +
                  Minv * J.transpose() * dLam;
  P.null_dot = -(P.inverse_dot * J + P.inverse * *J_dot);
  return P;
}

Mat moore_penrose_null(const Mat& J, double damping) {
  const auto n = J.rows(), nv = J.cols();
  const Mat Jp = J.transpose() *
                 Mat(J * J.transpose() + damping * damping * Mat::Identity(n, n)).inverse();
  return Mat::Identity(nv, nv) - Jp * J;
}

}  // namespace impedance_lab

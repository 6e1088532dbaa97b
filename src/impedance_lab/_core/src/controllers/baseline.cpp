// controllers/baseline.py InverseDynamicsController: resolved-acceleration inverse dynamics.
#include "impedance_lab/controllers/baseline.hpp"

#include <Eigen/LU>

namespace impedance_lab {

Baseline::Baseline(std::shared_ptr<Robot> robot, double dt, const BaselineOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.Kp.size() == robot_->n() && o_.Kv.size() == robot_->n(),
          "baseline Kp and Kv need one entry per task axis");
  general_ = o_.null_space.active || o_.damping != 0.0;
  require(general_ || robot_->n() == robot_->nv(),
          "the baseline needs a square task Jacobian without a null-space task");
}

Vec Baseline::compute(const Sample& s, const Target& t) {
  const Vec e = robot_->difference(t.x, s.x);
  const Vec a = t.ddx + o_.Kv.cwiseProduct(t.dx - s.dx) + o_.Kp.cwiseProduct(e);
  Vec ddq;
  if (!general_) {
    ddq = s.J.partialPivLu().solve(Vec(a - s.dJ * s.dq));
  } else {  // J⁺ᴹ and the posture torque through N M⁻¹ (baseline.py, Khatib)
    const Mat M = robot_->mass_matrix(s.q);
    const Projection P = dynamically_consistent(s.J, M, nullptr, nullptr, o_.damping);
    ddq = P.inverse * (a - s.dJ * s.dq);
    if (o_.null_space.active) {
      ddq = ddq + P.null * M.partialPivLu().solve(o_.null_space.torque(*robot_, s.q, s.dq));
    }
  }
  return robot_->rnea(s.q, s.dq, ddq) + s.J.transpose() * s.force;
}

}  // namespace impedance_lab

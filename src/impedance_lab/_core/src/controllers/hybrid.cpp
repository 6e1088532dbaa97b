// controllers/hybrid.py HybridForcePositionController (Raibert–Craig, Λ of the believed model).
#include "impedance_lab/controllers/hybrid.hpp"

#include <Eigen/LU>

namespace impedance_lab {

Hybrid::Hybrid(std::shared_ptr<Robot> robot, double dt, const HybridOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.Kp.size() == robot_->n() && o_.Kd.size() == robot_->n(),
          "hybrid Kp and Kd need one entry per task axis");
  require(robot_->n() == robot_->nv(), "hybrid needs a square task Jacobian");
  integral_.configure(o_.integral_rule, dt);
  reset(Sample(), Target());
}

void Hybrid::reset(const Sample&, const Target&) { integral_.reset(robot_->n()); }

Vec Hybrid::compute(const Sample& s, const Target& t) {
  const auto n = robot_->n();
  const Mat& S = t.selection;
  const Mat P = Mat::Identity(n, n) - S;
  const Vec e = robot_->difference(t.x_d, s.x);
  const Vec a_p = P * (t.ddx_d + o_.Kd.cwiseProduct(t.dx_d - s.dx) + o_.Kp.cwiseProduct(e));
  const Vec df = t.f_d - s.force;
  const Vec sdf = S * df;
  integral_.before(sdf);  // backward, trapezoid
  const Vec f_c = S * (t.f_d + o_.KF * df + o_.KI * integral_.value());
  const Mat M = robot_->mass_matrix(s.q);
  const Mat Lam = Mat(s.J * M.partialPivLu().solve(Mat(s.J.transpose()))).inverse();  // Λ [kg]
  const Vec a = a_p - o_.Kv * (S * s.dx) - s.dJ * s.dq;
  Vec tau = s.J.transpose() * (Lam * a + f_c);
  tau = tau + robot_->coriolis_matrix(s.q, s.dq) * s.dq;
  integral_.after(sdf);  // forward
  return tau + robot_->gravity_torque(s.q);
}

Vec Hybrid::states() const { return Vec::Constant(1, integral_.value().norm()); }

}  // namespace impedance_lab

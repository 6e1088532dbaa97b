// controllers/impedance.py ImpedanceController: τ = g + Jᵀ(K e + D ė [+ f_d]) [+ C q̇].
#include "impedance_lab/controllers/impedance.hpp"

namespace impedance_lab {

Impedance::Impedance(std::shared_ptr<Robot> robot, double dt, const ImpedanceOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.K.size() == robot_->n() && o_.D.size() == robot_->n(),
          "impedance K and D need one entry per task axis");
}

Vec Impedance::compute(const Sample& s, const Target& t) {
  const Vec e = robot_->difference(t.x_d, s.x);
  Vec f = o_.K.cwiseProduct(e) + o_.D.cwiseProduct(t.dx_d - s.dx);  // [N | N·m]
  if (o_.force_feedforward) f = f + t.f_d;
  Vec tau = robot_->gravity_torque(s.q) + s.J.transpose() * f;
  if (o_.coriolis) tau = tau + robot_->coriolis_matrix(s.q, s.dq) * s.dq;
  return tau;
}

}  // namespace impedance_lab

// simulation/plant.py Plant: ABA with the contact law and the joint forces, RK4 with τ held.
#include "impedance_lab/plant.hpp"

namespace impedance_lab {

Plant::Plant(std::shared_ptr<Robot> robot, std::shared_ptr<ContactLaw> contact,
             std::vector<std::shared_ptr<JointForce>> joint_forces, const PlantOptions& options,
             std::vector<std::shared_ptr<ExternalWrench>> wrenches)
    : robot_(std::move(robot)), contact_(std::move(contact)),
      joint_forces_(std::move(joint_forces)), wrenches_(std::move(wrenches)),
      substeps_(options.substeps),
      J_lin_(Mat3X::Zero(3, robot_->nv())) {
  require(substeps_ >= 1, "substeps must be >= 1");
  for (const auto& w : wrenches_) require(w != nullptr, "a missing external wrench");
}

void Plant::at_stage(Eigen::Index row, int j, double t) {
  if (contact_) contact_->at_stage(row, j);
  for (const auto& w : wrenches_) w->at_stage(row, j, t);
}

ContactForce Plant::sample(int k, const Vec& q, const Vec& dq) {
  if (!contact_) return ContactForce();
  contact_->at_sample(k);
  robot_->tool_point(q, p_, J_lin_);
  return contact_->force(p_, J_lin_ * dq);
}

Vec Plant::acceleration(const Vec& q, const Vec& v, const Vec& tau_held) {
  Vec tau = tau_held;
  for (const auto& law : joint_forces_) law->add(v, tau);
  if (contact_) {
    robot_->tool_point(q, p_, J_lin_);
    const ContactForce f = contact_->force(p_, J_lin_ * v);
    if ((f.on_robot.array() != 0.0).any()) tau = tau + J_lin_.transpose() * f.on_robot;
  }
  for (const auto& w : wrenches_) w->add(*robot_, q, tau);
  return robot_->aba(q, v, tau);
}

void Plant::step(int k, double dt, Vec& q, Vec& v, const Vec& tau) {
  const double h = dt / substeps_;
  const double t = static_cast<double>(k) * dt;  // t_k, as the Python loop computes it
  // Positions advance by q ⊕ δ: Robot::integrate for nq ≠ nv, plain q + δ (one expression,
  // no temporary) otherwise.
  const bool flat = robot_->nq() == robot_->nv();
  const auto advance = [&](const Vec& from, const auto& delta) -> Vec {
    if (flat) return from + delta;
    return robot_->integrate(from, Vec(delta));
  };
  for (int i = 0; i < substeps_; ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(k) * substeps_ + i;
    const double ti = t + i * h;  // the stage times t_i, t_i + h/2, t_i + h of Plant.step
    at_stage(row, 0, ti);
    const Vec a1 = acceleration(q, v, tau);
    const Vec q2 = advance(q, 0.5 * h * v), v2 = v + 0.5 * h * a1;
    at_stage(row, 1, ti + 0.5 * h);
    const Vec a2 = acceleration(q2, v2, tau);
    const Vec q3 = advance(q, 0.5 * h * v2), v3 = v + 0.5 * h * a2;
    const Vec a3 = acceleration(q3, v3, tau);
    const Vec q4 = advance(q, h * v3), v4 = v + h * a3;
    at_stage(row, 2, ti + h);
    const Vec a4 = acceleration(q4, v4, tau);
    q = advance(q, (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4));
    v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
}

}  // namespace impedance_lab

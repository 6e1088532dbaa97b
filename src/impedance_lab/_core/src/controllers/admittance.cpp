// controllers/admittance.py AdmittanceController: x_r = x_d + x_a, IK, joint PD + g.
#include "impedance_lab/controllers/admittance.hpp"

#include <Eigen/LU>

namespace impedance_lab {

Admittance::Admittance(std::shared_ptr<Robot> robot, double dt, const AdmittanceOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.zoh.rows() == robot_->n() && o_.zoh.cols() == 6, "admittance zoh must be (n, 6)");
  require(robot_->n() == robot_->nv(), "admittance needs a square task Jacobian");
}

void Admittance::reset(const Sample& s, const Target&) {
  // The inner gains from the believed M's diagonal at the start (admittance.py reset).
  const Vec m_jj = robot_->mass_matrix(s.q).diagonal();
  const double w = o_.inner_bandwidth;
  Kp_ = m_jj * (w * w);      // [N·m/rad]
  Kv_ = 2.0 * m_jj * w;      // [N·m·s/rad]
  q_r_ = s.q;
  x_a_ = Vec::Zero(robot_->n());
  dx_a_ = Vec::Zero(robot_->n());
  have_prev_ = false;
}

void Admittance::advance(const Vec& u) {
  for (int i = 0; i < robot_->n(); ++i) {  // z⁺ = Φ z + Γ u, exact for u held
    const auto z = o_.zoh.row(i);
    const double xa = z[0] * x_a_[i] + z[1] * dx_a_[i] + z[4] * u[i];
    const double dxa = z[2] * x_a_[i] + z[3] * dx_a_[i] + z[5] * u[i];
    x_a_[i] = xa;
    dx_a_[i] = dxa;
  }
}

Vec Admittance::compute(const Sample& s, const Target& t) {
  const int n = robot_->n(), nv = robot_->nv();
  const Vec force_error = t.f_d - s.force;
  if (o_.integral_rule == Rule::backward) {  // u_k held over the period before sample k
    advance(force_error);
  } else if (o_.integral_rule == Rule::trapezoid) {  // (u_{k−1} + u_k)/2 held over it
    if (have_prev_) advance(Vec(0.5 * (prev_error_ + force_error)));
    prev_error_ = force_error;
    have_prev_ = true;
  }
  const Vec x_r = t.x_d + x_a_, dx_r = t.dx_d + dx_a_;
  Vec x_qr(n);
  Mat J_r(n, nv), dJ_r(n, nv);
  robot_->kinematics(q_r_, Vec::Zero(nv), x_qr, J_r, dJ_r);
  const Vec correction = o_.ik_gain * robot_->difference(x_r, x_qr);
  const Vec dq_r = J_r.partialPivLu().solve(Vec(dx_r + correction));  // [rad/s]
  Vec tau = Kp_.cwiseProduct(robot_->configuration_difference(s.q, q_r_)) +
            Kv_.cwiseProduct(dq_r - s.dq);
  tau = tau + robot_->gravity_torque(s.q);
  q_r_ = robot_->integrate(q_r_, dt_ * dq_r);  // q_r ⊕ T_s q̇_r (q_r + T_s q̇_r on R^n)
  if (o_.integral_rule == Rule::forward) advance(force_error);  // u_k held over the next period
  return tau;
}

Vec Admittance::states() const { return Vec::Constant(1, x_a_.norm()); }

// admittance.py state_fields: x_a, ẋ_a, the flag and q_r (nq), then (trapezoid) the flag and
// the previous f_d − f_e. K_p, K_v are fixed at the run's start (not state).
Vec Admittance::state() const {
  const Eigen::Index n = robot_->n();
  StateOut out;
  out.put(x_a_.size() ? x_a_ : Vec(Vec::Zero(n)));
  out.put(dx_a_.size() ? dx_a_ : Vec(Vec::Zero(n)));
  out.maybe(q_r_.size() > 0, q_r_, robot_->nq());
  if (o_.integral_rule == Rule::trapezoid) out.maybe(have_prev_, prev_error_, n);
  return out.vector();
}

void Admittance::set_state(const Vec& z) {
  const Eigen::Index n = robot_->n();
  StateIn in(z);
  x_a_ = in.vec(n);
  dx_a_ = in.vec(n);
  const bool have_q_r = in.flag();
  q_r_ = in.vec(robot_->nq());
  if (!have_q_r) q_r_.resize(0);
  if (o_.integral_rule == Rule::trapezoid) {
    have_prev_ = in.flag();
    prev_error_ = in.vec(n);
  }
  in.done();
}

}  // namespace impedance_lab

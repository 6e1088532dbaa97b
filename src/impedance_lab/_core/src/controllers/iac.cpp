// controllers/iac.py PassivityAdaptiveController, eqs. 15–23.
#include "impedance_lab/controllers/iac.hpp"

#include <Eigen/LU>

namespace impedance_lab {

IAC::IAC(std::shared_ptr<Robot> robot, double dt, const IACOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.parameterization != nullptr, "IAC needs a parameterization");
  const int m = o_.parameterization->size();
  require(o_.p0.size() == m && o_.gamma_inv.size() == m, "IAC p0 and gamma need m entries");
  require(o_.K_D.size() == robot_->n(), "IAC K_D needs one entry per task axis");
  general_ = o_.null_space.active || o_.damping != 0.0;
  require(general_ || robot_->n() == robot_->nv(),
          "IAC needs a square task Jacobian without a null-space task");
  K_D_ = o_.K_D.asDiagonal();
  lambda2_integral_ = o_.lambda2 * o_.integral_scale;
  force_integral_.configure(o_.integral_rule, dt, o_.integral_leak);
  reset(Sample(), Target());
}

void IAC::reset(const Sample&, const Target&) {
  p_hat_ = o_.p0;
  force_integral_.reset(robot_->n());
  have_prev_rate_ = false;
}

void IAC::joint_reference(const Sample& s, const Vec& dx_r, const Vec& ddx_r, Vec& dq_r,
                          Vec& ddq_r, Vec& null_damping) const {
  if (!general_) {
    const Mat J_inv = s.J.inverse();
    dq_r = J_inv * dx_r;                    // [rad/s]
    ddq_r = J_inv * (ddx_r - s.dJ * dq_r);  // [rad/s²]
    return;
  }
  // J⁺ᴹ of the believed model, exact q̈_r (iac.py, "Redundant arms").
  const Mat M = robot_->mass_matrix(s.q);
  const Mat C = robot_->coriolis_matrix(s.q, s.dq);
  const Mat M_dot = C + C.transpose();
  const Projection P = dynamically_consistent(s.J, M, &s.dJ, &M_dot, o_.damping);
  dq_r = P.inverse * dx_r;
  ddq_r = P.inverse_dot * dx_r + P.inverse * ddx_r;
  if (!o_.null_space.active) return;
  const NullSpace& ns = o_.null_space;
  const Vec rate = ns.stiffness.cwiseQuotient(ns.damping);  // K_n / D_n [1/s]
  const Vec dq_n = rate.cwiseProduct(ns.offset(*robot_, s.q));  // [rad/s]
  const Vec ddq_n = -rate.cwiseProduct(s.dq);               // [rad/s²]
  dq_r = dq_r + P.null * dq_n;
  ddq_r = ddq_r + P.null_dot * dq_n + P.null * ddq_n;
  null_damping = P.null.transpose() * ns.damping.cwiseProduct(P.null * (dq_r - s.dq));
}

Vec IAC::compute(const Sample& s, const Target& t) {
  const Vec dx_err = robot_->difference(t.x, s.x);
  const Vec ddx_err = t.dx - s.dx;
  const Vec df = t.selection * (t.f_d - s.force);  // Δf [N]
  const bool hold = held(s, t);
  force_integral_.before(df, hold);  // backward, trapezoid: ∫Δf includes sample k
  const Vec dx_r =
      t.dx + o_.lambda1 * dx_err + lambda2_integral_ * force_integral_.value();  // eq. 20
  const Vec ddx_r = t.ddx + o_.lambda1 * ddx_err + o_.lambda2 * df;                  // eq. 21
  Vec dq_r, ddq_r, null_damping;
  joint_reference(s, dx_r, ddx_r, dq_r, ddq_r, null_damping);
  const Mat W = o_.parameterization->regressor(*robot_, s.q, s.dq, dq_r, ddq_r);
  const Vec sv = dq_r - s.dq;  // q̇_r − q̇ [rad/s]
  Vec damping;
  if (o_.kd_space == DampingSpace::task) damping = s.J.transpose() * (K_D_ * (s.J * sv));
  else if (o_.kd_space == DampingSpace::paper) damping = K_D_ * (s.J.transpose() * (s.J * sv));
  else damping = K_D_ * sv;  // per joint
  if (null_damping.size() > 0) damping = damping + null_damping;  // Nᵀ D_n N (q̇_r − q̇)
  if (o_.adapt && o_.adaptation_rule != Rule::forward) {  // eq. 23, p̂ includes sample k
    const Vec rate = o_.gamma_inv.cwiseProduct(W.transpose() * sv);
    if (o_.adaptation_rule == Rule::backward) {
      p_hat_ = p_hat_ + dt_ * rate;
    } else {
      if (have_prev_rate_) p_hat_ = p_hat_ + (0.5 * dt_) * (prev_rate_ + rate);
      prev_rate_ = rate;
      have_prev_rate_ = true;
    }
  }
  const Vec tau = W * p_hat_ + damping + s.J.transpose() * s.force;  // eq. 22
  if (o_.adapt && o_.adaptation_rule == Rule::forward) {
    p_hat_ = p_hat_ + dt_ * o_.gamma_inv.cwiseProduct(W.transpose() * sv);  // eq. 23
  }
  force_integral_.after(df, hold);  // forward: ∫Δf of the samples before k + 1
  return tau;
}

bool IAC::held(const Sample& s, const Target& t) const {  // no contact measured: hold ∫Δf
  return o_.integral_hold_below > 0.0 &&
         (t.selection * s.force).norm() <= o_.integral_hold_below;
}

Vec IAC::states() const {
  const auto m = p_hat_.size();
  Vec out(2 + m);
  out[0] = (p_hat_ - o_.p0).norm();
  out[1] = force_integral_.value().norm();
  out.tail(m) = p_hat_;
  return out;
}

// iac.py state_fields: p̂, ∫Δf (and its trapezoid memory), then (trapezoid adaptation) the
// flag and the previous Γ⁻¹ Wᵀ s.
Vec IAC::state() const {
  StateOut out;
  out.put(p_hat_);
  force_integral_.write_state(out);
  if (o_.adaptation_rule == Rule::trapezoid) out.maybe(have_prev_rate_, prev_rate_, p_hat_.size());
  return out.vector();
}

void IAC::set_state(const Vec& z) {
  StateIn in(z);
  const Eigen::Index m = o_.p0.size();
  p_hat_ = in.vec(m);
  force_integral_.read_state(in);
  if (o_.adaptation_rule == Rule::trapezoid) {
    have_prev_rate_ = in.flag();
    prev_rate_ = in.vec(m);
  }
  in.done();
}

}  // namespace impedance_lab

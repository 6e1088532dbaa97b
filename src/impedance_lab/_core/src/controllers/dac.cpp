// controllers/dac.py DirectAdaptiveController, eqs. 8–14.
#include "impedance_lab/controllers/dac.hpp"

#include <cmath>

namespace impedance_lab {

DAC::DAC(std::shared_ptr<Robot> robot, double dt, const DACOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  const int n = robot_->n();
  require(o_.K1.size() == n, "DAC K1 needs one entry per task axis");
  require(o_.alpha0.size() == 4 && o_.alpha1.size() == 4 && o_.beta.size() == 4,
          "DAC alpha0, alpha1 and beta need 4 entries");
  require((o_.f_a0.size() == 0 || o_.f_a0.size() == n) &&
              (o_.A0.size() == 0 || (o_.A0.rows() == n && o_.A0.cols() == n)) &&
              (o_.B0.size() == 0 || (o_.B0.rows() == n && o_.B0.cols() == n)) &&
              (o_.K_a0.size() == 0 || (o_.K_a0.rows() == n && o_.K_a0.cols() == n)),
          "DAC initial gains must be (n,) and (n, n)");
  K1_ = o_.K1.asDiagonal();
  alpha_constant_ = (o_.alpha1.array() == 0.0).all();
  for (int i = 0; i < 4; ++i) {
    keep_[i] = 1.0 - dt * o_.alpha0[i];
    dt_beta_[i] = dt * o_.beta[i];
  }
  reset(Sample(), Target());
}

void DAC::reset(const Sample&, const Target&) {
  const int n = robot_->n();
  f_a_ = o_.f_a0.size() ? o_.f_a0 : Vec::Zero(n);
  A_ = o_.A0.size() ? o_.A0 : Mat::Zero(n, n);
  B_ = o_.B0.size() ? o_.B0 : Mat::Zero(n, n);
  K_a_ = o_.K_a0.size() ? o_.K_a0 : Mat::Zero(n, n);
  have_prev_ = false;
}

// dac.py state_fields: f_a, A, B, K_a (row-major), then (trapezoid) the flag and the previous
// σ, ẋ_r, ẍ_r, α.
Vec DAC::state() const {
  const Eigen::Index n = robot_->n();
  StateOut out;
  out.put(f_a_);
  out.put(A_);
  out.put(B_);
  out.put(K_a_);
  if (o_.adaptation_rule == Rule::trapezoid) {
    out.flag(have_prev_);
    if (have_prev_) {
      out.put(prev_sigma_);
      out.put(prev_dx_r_);
      out.put(prev_ddx_r_);
      out.put(Eigen::Map<const Eigen::Vector4d>(prev_alpha_));
    } else {
      out.zeros(3 * n + 4);
    }
  }
  return out.vector();
}

void DAC::set_state(const Vec& z) {
  const Eigen::Index n = robot_->n();
  StateIn in(z);
  f_a_ = in.vec(n);
  A_ = in.mat(n, n);
  B_ = in.mat(n, n);
  K_a_ = in.mat(n, n);
  if (o_.adaptation_rule == Rule::trapezoid) {
    have_prev_ = in.flag();
    prev_sigma_ = in.vec(n);
    prev_dx_r_ = in.vec(n);
    prev_ddx_r_ = in.vec(n);
    for (double& a : prev_alpha_) a = in.next();
  }
  in.done();
}

void DAC::alphas(const Sample& s, double alpha[4]) const {
  if (alpha_constant_) {
    for (int i = 0; i < 4; ++i) alpha[i] = o_.alpha0[i];
    return;
  }
  const double speed = std::sqrt(s.dx.dot(s.dx));  // ‖ẋ‖ [m/s]
  for (int i = 0; i < 4; ++i) alpha[i] = o_.alpha0[i] + o_.alpha1[i] * speed;
}

Vec DAC::compute(const Sample& s, const Target& t) {
  const double lam = o_.Lambda;
  const Vec e = robot_->difference(t.x, s.x);
  const Vec de = t.dx - s.dx;
  const Vec sigma = de + lam * e;      // eq. 8 [m/s]
  const Vec dx_r = t.dx + lam * e;     // eq. 9 [m/s]
  const Vec ddx_r = t.ddx + lam * de;  // [m/s²]
  if (o_.adaptation_rule == Rule::backward) {  // X_k = (X_{k−1} + T_s β u_k)/(1 + T_s α_k)
    double alpha[4], inv[4];
    alphas(s, alpha);
    for (int i = 0; i < 4; ++i) inv[i] = 1.0 / (1.0 + dt_ * alpha[i]);
    f_a_ = inv[0] * (f_a_ + dt_beta_[0] * sigma);                                  // eq. 11
    A_ = inv[1] * (A_ + dt_beta_[1] * (sigma * ddx_r.transpose()));                // eq. 12
    B_ = inv[2] * (B_ + dt_beta_[2] * (sigma * dx_r.transpose()));                 // eq. 13
    K_a_ = inv[3] * (K_a_ + dt_beta_[3] * (sigma * sigma.transpose()));            // eq. 14
  } else if (o_.adaptation_rule == Rule::trapezoid) {
    // X_k = ((1 − T_s α_{k−1}/2) X_{k−1} + T_s β (u_{k−1} + u_k)/2) / (1 + T_s α_k/2)
    double alpha[4];
    alphas(s, alpha);
    if (have_prev_) {
      double a[4], b[4], h[4];
      for (int i = 0; i < 4; ++i) {
        a[i] = 1.0 - 0.5 * dt_ * prev_alpha_[i];
        b[i] = 1.0 / (1.0 + 0.5 * dt_ * alpha[i]);
        h[i] = 0.5 * dt_beta_[i];
      }
      f_a_ = b[0] * (a[0] * f_a_ + h[0] * (prev_sigma_ + sigma));
      A_ = b[1] * (a[1] * A_ + h[1] * (prev_sigma_ * prev_ddx_r_.transpose() +
                                       sigma * ddx_r.transpose()));
      B_ = b[2] * (a[2] * B_ + h[2] * (prev_sigma_ * prev_dx_r_.transpose() +
                                       sigma * dx_r.transpose()));
      K_a_ = b[3] * (a[3] * K_a_ + h[3] * (prev_sigma_ * prev_sigma_.transpose() +
                                           sigma * sigma.transpose()));
    }
    prev_sigma_ = sigma;
    prev_dx_r_ = dx_r;
    prev_ddx_r_ = ddx_r;
    for (int i = 0; i < 4; ++i) prev_alpha_[i] = alpha[i];
    have_prev_ = true;
  }
  const Vec f_c = A_ * ddx_r + B_ * dx_r + f_a_ + s.force + (K1_ + K_a_) * sigma;  // eq. 10 [N]
  Vec tau = s.J.transpose() * f_c;  // [N·m]
  if (o_.null_space.active) {  // τ += Nᵀ τ₀, N from the Moore–Penrose inverse (no model)
    tau = tau + moore_penrose_null(s.J, o_.damping).transpose() * o_.null_space.torque(*robot_, s.q, s.dq);
  }
  if (o_.adaptation_rule != Rule::forward) return tau;
  double keep[4];  // forward: X_{k+1} = (1 − T_s α_k) X_k + T_s β u_k, after τ_k
  if (alpha_constant_) {
    for (int i = 0; i < 4; ++i) keep[i] = keep_[i];
  } else {
    const double speed = std::sqrt(s.dx.dot(s.dx));  // ‖ẋ‖ [m/s]
    for (int i = 0; i < 4; ++i) keep[i] = 1.0 - dt_ * (o_.alpha0[i] + o_.alpha1[i] * speed);
  }
  f_a_ = keep[0] * f_a_ + dt_beta_[0] * sigma;                          // eq. 11
  A_ = keep[1] * A_ + dt_beta_[1] * (sigma * ddx_r.transpose());        // eq. 12
  B_ = keep[2] * B_ + dt_beta_[2] * (sigma * dx_r.transpose());         // eq. 13
  K_a_ = keep[3] * K_a_ + dt_beta_[3] * (sigma * sigma.transpose());    // eq. 14
  return tau;
}

Vec DAC::states() const {
  Vec out(4);
  out << f_a_.norm(), A_.norm(), B_.norm(), K_a_.norm();
  return out;
}

}  // namespace impedance_lab

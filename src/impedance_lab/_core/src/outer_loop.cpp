// outer_loop.py HybridImpedance, eqs. 4–7.
#include "impedance_lab/outer_loop.hpp"

#include <cmath>

namespace impedance_lab {

OuterLoop::OuterLoop(std::shared_ptr<Robot> robot, double dt, const OuterLoopOptions& options)
    : robot_(std::move(robot)), dt_(dt) {
  const int n = robot_->n();
  require(options.M_d.size() == n && options.B_d.size() == n && options.K_d.size() == n,
          "M_d, B_d and K_d need one entry per task axis");
  require(options.selection.rows() == n && options.selection.cols() == n, "S must be (n, n)");
  require((options.M_d.array() > 0.0).all(), "M_d must be positive");
  M_inv_ = options.M_d.cwiseInverse();
  B_d_ = options.B_d;
  K_d_ = options.K_d;
  S_ = options.selection;
  I_minus_S_ = Mat::Identity(n, n) - S_;
  turning_ = options.turning;
  d_ = Vec::Zero(n);
}

const Vec& OuterLoop::turn(const Vec3& normal) {
  const int n = robot_->n();
  d_.setZero();
  for (int i = 0; i < robot_->nl(); ++i) d_[i] = -normal[robot_->lin_rows()[i]];
  const double norm = std::sqrt(d_.dot(d_));
  if (norm > 1e-12) {
    d_ /= norm;
  } else {
    d_.setZero();
  }
  S_ = d_ * d_.transpose();
  I_minus_S_ = Mat::Identity(n, n) - S_;
  return d_;
}

void OuterLoop::reset(const Vec& x, const Vec& dx) {
  x_t_ = x;
  dx_t_ = dx;
}

void OuterLoop::step(const Sample& s, const Vec& x_d, const Vec& dx_d, const Vec& ddx_d,
                     const Vec& f_d, Target& target) {
  const Vec ddx_tf = M_inv_.cwiseProduct(Vec((-B_d_).cwiseProduct(s.dx) + f_d - s.force));  // eq. 5
  const Vec ddx_ti =
      ddx_d + M_inv_.cwiseProduct(Vec(B_d_.cwiseProduct(dx_d - s.dx) +
                                      K_d_.cwiseProduct(robot_->difference(x_d, s.x)) -
                                      s.force));  // eq. 7
  target.ddx = S_ * ddx_tf + I_minus_S_ * ddx_ti;
  target.x = x_t_;
  target.dx = dx_t_;
  target.x_d = x_d;
  target.dx_d = dx_d;
  target.ddx_d = ddx_d;
  target.f_d = f_d;
  if (target.selection.size() == 0 || turning_) target.selection = S_;
  dx_t_ = dx_t_ + dt_ * target.ddx;  // eq. 4, forward Euler
  x_t_ = x_t_ + dt_ * dx_t_;
}

Vec OuterLoop::state() const {  // zeros before the first reset, as HybridImpedance's
  const Eigen::Index n = M_inv_.size();
  StateOut out;
  out.put(x_t_.size() ? x_t_ : Vec(Vec::Zero(n)));
  out.put(dx_t_.size() ? dx_t_ : Vec(Vec::Zero(n)));
  return out.vector();
}

void OuterLoop::set_state(const Vec& z) {
  StateIn in(z);
  const Eigen::Index n = M_inv_.size();
  x_t_ = in.vec(n);
  dx_t_ = in.vec(n);
  in.done();
}

}  // namespace impedance_lab

// controllers/parallel.py ParallelForcePositionController.
#include "impedance_lab/controllers/parallel.hpp"

#include <Eigen/LU>

namespace impedance_lab {

Parallel::Parallel(std::shared_ptr<Robot> robot, double dt, const ParallelOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.Kp.size() == robot_->n() && o_.Kd.size() == robot_->n(),
          "parallel Kp and Kd need one entry per task axis");
  require(robot_->n() == robot_->nv(), "parallel needs a square task Jacobian");
  integral_.configure(o_.integral_rule, dt);
  reset(Sample(), Target());
}

void Parallel::reset(const Sample&, const Target&) { integral_.reset(robot_->n()); }

Vec Parallel::compute(const Sample& s, const Target& t) {
  const Vec df = t.f_d - s.force;
  integral_.before(df);  // backward, trapezoid
  const Vec x_F = o_.KF * df + o_.KI * integral_.value();  // [m]
  const Vec e = robot_->difference(t.x_d, s.x) + x_F;
  const Vec a = t.ddx_d + o_.Kd.cwiseProduct(t.dx_d - s.dx) + o_.Kp.cwiseProduct(e);
  const Vec ddq = s.J.partialPivLu().solve(Vec(a - s.dJ * s.dq));
  integral_.after(df);  // forward
  return robot_->rnea(s.q, s.dq, ddq) + s.J.transpose() * s.force;
}

Vec Parallel::states() const { return Vec::Constant(1, integral_.value().norm()); }

}  // namespace impedance_lab

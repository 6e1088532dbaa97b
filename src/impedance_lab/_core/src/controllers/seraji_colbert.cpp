// controllers/seraji_colbert.py AdaptiveForceTrackingImpedance.
#include "impedance_lab/controllers/seraji_colbert.hpp"

namespace impedance_lab {

SerajiColbert::SerajiColbert(std::shared_ptr<Robot> robot, double dt,
                             const SerajiColbertOptions& options)
    : Controller(std::move(robot), dt), o_(options) {
  require(o_.K.size() == robot_->n() && o_.D.size() == robot_->n(),
          "seraji_colbert K and D need one entry per task axis");
  integral_.configure(o_.integral_rule, dt);
  reset(Sample(), Target());
}

void SerajiColbert::reset(const Sample&, const Target&) { integral_.reset(robot_->n()); }

Vec SerajiColbert::compute(const Sample& s, const Target& t) {
  const Vec df = t.selection * (t.f_d - s.force);
  integral_.before(df);  // backward, trapezoid
  const Vec shift = o_.kp * df + o_.ki * integral_.value();  // r − x_d [m]
  const Vec e = robot_->difference(t.x_d, s.x) + shift;
  const Vec f = o_.K.cwiseProduct(e) + o_.D.cwiseProduct(t.dx_d - s.dx);  // [N]
  Vec tau = robot_->gravity_torque(s.q) + s.J.transpose() * f;
  tau = tau + robot_->coriolis_matrix(s.q, s.dq) * s.dq;
  integral_.after(df);  // forward
  return tau;
}

Vec SerajiColbert::states() const { return Vec::Constant(1, (o_.ki * integral_.value()).norm()); }

}  // namespace impedance_lab

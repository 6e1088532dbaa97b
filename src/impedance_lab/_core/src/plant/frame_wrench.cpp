#include "impedance_lab/plant/frame_wrench.hpp"

namespace impedance_lab {

FrameWrench::FrameWrench(const FrameWrenchOptions& options) : o_(options) {
  require(o_.frame >= 0, "frame wrench: frame index must be >= 0");
}

void FrameWrench::at_stage(Eigen::Index row, int j, double t) {
  w_.head<3>() = o_.force ? o_.force->value(t, row, j) : Vec3::Zero();
  w_.tail<3>() = o_.torque ? o_.torque->value(t, row, j) : Vec3::Zero();
}

void FrameWrench::add(Robot& robot, const Vec& q, Vec& tau) {
  robot.frame_jacobian(q, o_.frame, J6_);
  tau = tau + J6_.transpose() * w_;
}

}  // namespace impedance_lab

#include "impedance_lab/plant/frame_wrench.hpp"

namespace impedance_lab {

FrameWrench::FrameWrench(const FrameWrenchOptions& options) : o_(options) {
  require(o_.force_stage.cols() == 9 && o_.torque_stage.cols() == 9 &&
              o_.force_stage.rows() == o_.torque_stage.rows(),
          "frame wrench: force_stage and torque_stage must be (N·substeps, 9)");
  require(o_.frame >= 0, "frame wrench: frame index must be >= 0");
}

void FrameWrench::at_stage(Eigen::Index row, int j) {
  require(row < o_.force_stage.rows(), "frame wrench: stage table too short");
  for (int a = 0; a < 3; ++a) {
    w_[a] = o_.force_stage(row, 3 * j + a);
    w_[3 + a] = o_.torque_stage(row, 3 * j + a);
  }
}

void FrameWrench::add(Robot& robot, const Vec& q, Vec& tau) {
  robot.frame_jacobian(q, o_.frame, J6_);
  tau = tau + J6_.transpose() * w_;
}

}  // namespace impedance_lab

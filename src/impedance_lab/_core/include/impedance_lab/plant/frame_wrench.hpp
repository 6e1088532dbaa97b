// environment/disturbances/wrench.py WrenchDisturbance: τ += J_linᵀ f(t) + J_angᵀ m(t), f and
// m in world axes at a frame's origin (LOCAL_WORLD_ALIGNED Jacobian), each a WrenchProfile
// evaluated at the RK4 stage's time.
#pragma once

#include <memory>

#include "impedance_lab/external_wrench.hpp"
#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct FrameWrenchOptions {
  int frame = 0;                          // index of the frame in the plant's model
  std::shared_ptr<WrenchProfile> force;   // f(t) [N]; null: zero
  std::shared_ptr<WrenchProfile> torque;  // m(t) [N·m]; null: zero
};

class FrameWrench : public ExternalWrench {
 public:
  explicit FrameWrench(const FrameWrenchOptions& options);
  void at_stage(Eigen::Index row, int j, double t) override;
  void add(Robot& robot, const Vec& q, Vec& tau) override;

 private:
  FrameWrenchOptions o_;
  Eigen::Matrix<double, 6, 1> w_ = Eigen::Matrix<double, 6, 1>::Zero();  // (f, m) selected
  Mat J6_;
};

}  // namespace impedance_lab

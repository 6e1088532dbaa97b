// environment/disturbances/wrench.py WrenchDisturbance: τ += J_linᵀ f(t) + J_angᵀ m(t), f and
// m in world axes at a frame's origin (LOCAL_WORLD_ALIGNED Jacobian); f(t), m(t) arrive
// tabulated at the RK4 stage times, as K_e(t) does.
#pragma once

#include "impedance_lab/external_wrench.hpp"

namespace impedance_lab {

struct FrameWrenchOptions {
  int frame = 0;        // index of the frame in the plant's model
  RowMat force_stage;   // f at t_i, t_i + h/2, t_i + h: x y z per stage [N], (N·substeps, 9)
  RowMat torque_stage;  // m likewise [N·m], (N·substeps, 9)
};

class FrameWrench : public ExternalWrench {
 public:
  explicit FrameWrench(const FrameWrenchOptions& options);
  void at_stage(Eigen::Index row, int j) override;
  void add(Robot& robot, const Vec& q, Vec& tau) override;

 private:
  FrameWrenchOptions o_;
  Eigen::Matrix<double, 6, 1> w_ = Eigen::Matrix<double, 6, 1>::Zero();  // (f, m) selected
  Mat J6_;
};

}  // namespace impedance_lab

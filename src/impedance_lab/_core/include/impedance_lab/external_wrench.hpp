// A wrench on the plant besides the contact (environment/disturbances: a push at a frame):
// it depends on time and configuration, so, like the contact law, it is told the instant
// (one of the three times of an RK4 stage: its row, j and time) before the plant asks for its
// joint torque.
#pragma once

#include "impedance_lab/robot.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

class ExternalWrench {
 public:
  virtual ~ExternalWrench() = default;
  // Select stage j (0: t_i, 1: t_i + h/2, 2: t_i + h) of RK4 substep `row` = k·substeps + i,
  // at time t [s].
  virtual void at_stage(Eigen::Index row, int j, double t) = 0;
  // Add this wrench's joint torque at configuration q [rad] (the selected instant) to tau
  // [N·m], with the plant's robot for the Jacobian.
  virtual void add(Robot& robot, const Vec& q, Vec& tau) = 0;
};

}  // namespace impedance_lab

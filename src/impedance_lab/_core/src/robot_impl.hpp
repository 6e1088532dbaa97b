// Internal: Pinocchio's side of impedance_lab::Robot (robot.cpp, robot_dynamics.cpp,
// robot_load.cpp): one unit when built (CMakeLists.txt), so that Pinocchio's headers, most of
// the engine's compile time, are parsed once.
#pragma once

#include <pinocchio/multibody.hpp>

#include "impedance_lab/robot.hpp"

namespace impedance_lab {

namespace pin = pinocchio;

// The argument type the pin library instantiates its algorithms with.
using CRef = Eigen::Ref<const Vec>;

// Pinocchio's model of the spec, field by field (robot_load.cpp).
pin::Model build_model(const RobotSpec& spec);

struct Robot::Impl {
  pin::Model model, model0;  // with gravity, and its gravity-free twin (inertial regressor)
  pin::Data data, data0;
  pin::FrameIndex fid;
  IVec ang_rows;
  Mat3 R_ref_T;
  pin::Data::Matrix6x J6, dJ6;

  Impl(pin::Model m, const RobotSpec& spec);
};

}  // namespace impedance_lab

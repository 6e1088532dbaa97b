// What flows through one control period (signals.py Sample and Target): the controllers see
// these and their own robot model only.
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

struct Sample {
  double t = 0.0;  // [s]
  Vec q, dq;       // [rad], [rad/s], (nv,)
  Vec x, dx;       // task position and velocity [m | rad], [m/s | rad/s], (n,)
  Vec force;       // measured force on the environment, task coordinates [N], (n,)
  Mat J, dJ;       // task Jacobian and its time derivative, (n, nv)
  // The tool frame in the world, filled for a Python controller only (TaskKinematics):
  Vec3 tool_position = Vec3::Zero();  // [m]
  Mat3 tool_rotation = Mat3::Identity();
  Mat J6;          // the world-aligned 6-D tool Jacobian (linear; angular), (6, nv)
};

struct Target {
  Vec x, dx, ddx;       // x_t, ẋ_t, ẍ_t of the outer loop (eqs. 4–7), (n,)
  Vec x_d, dx_d, ddx_d;  // the desired motion they came from, (n,)
  Vec f_d;              // desired force on the environment, task coordinates [N], (n,)
  Mat selection;        // S, projector on the force-controlled subspace, (n, n)
};

}  // namespace impedance_lab

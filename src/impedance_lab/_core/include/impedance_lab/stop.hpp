// Why a run ended (simulation/stop.py Stop, filled alike by both engines).
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

enum class StopKind : int {
  ok = 0,
  singular,          // σ_min(J) below its bound at a sample
  torque_nonfinite,  // τ not finite
  torque_bound,      // |τ_j| beyond max_torque
  state_nonfinite,   // q or q̇ not finite after the plant step
  speed_bound,       // |q̇_j| beyond max_joint_speed
  joint_limit,       // q_j left its URDF range
  interrupted        // a signal (Ctrl-C, SIGTERM) arrived
};

struct Stop {
  StopKind kind = StopKind::ok;
  double t = 0.0;      // when it was detected [s]
  int joint = -1;      // the joint at fault (-1: none)
  double value = 0.0;  // the torque [N·m], speed [rad/s], σ_min or q_j [rad] at fault
  Vec q;               // the joint positions then [rad] (empty when not recorded)
};

}  // namespace impedance_lab

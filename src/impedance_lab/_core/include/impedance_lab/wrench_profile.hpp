// A force or torque of time in world axes (environment/disturbances/profile.py WrenchProfile):
// a disturbance's f(t) or m(t). A built-in profile is evaluated at the RK4 stage's time; any
// other profile arrives tabulated at the stage times (row, j), as K_e(t) does.
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

class WrenchProfile {
 public:
  virtual ~WrenchProfile() = default;
  // w at time t [s], stage j (0: t_i, 1: t_i + h/2, 2: t_i + h) of RK4 substep `row` [N | N·m].
  virtual Vec3 value(double t, Eigen::Index row, int j) const = 0;
};

}  // namespace impedance_lab

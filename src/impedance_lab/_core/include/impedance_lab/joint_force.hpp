// A torque the joints feel besides the command (simulation/plant.py JointFriction): the plant
// adds every such law at each RK4 stage.
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

class JointForce {
 public:
  virtual ~JointForce() = default;
  // Add this law's torque at joint velocities v [rad/s] to tau [N·m].
  virtual void add(const Vec& v, Vec& tau) const = 0;
};

}  // namespace impedance_lab

// One stage between the controller's τ and the plant (actuators/actuator.py), applied in order.
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

class ActuatorStage {
 public:
  virtual ~ActuatorStage() = default;
  virtual void reset() {}
  // The torque applied [N·m], (nv,), for the commanded one.
  virtual Vec apply(const Vec& tau) = 0;
};

}  // namespace impedance_lab

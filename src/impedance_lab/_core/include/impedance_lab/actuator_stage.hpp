// One stage between the controller's τ and the plant (actuators/actuator.py), applied in order.
#pragma once

#include "impedance_lab/state.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

class ActuatorStage {
 public:
  virtual ~ActuatorStage() = default;
  virtual void reset() {}
  // The torque applied [N·m], (nv,), for the commanded one.
  virtual Vec apply(const Vec& tau) = 0;
  // Its memory between periods, as its Python twin's state_fields() (state.hpp), a held torque
  // of nv entries; none by default.
  virtual Vec state(int nv) const { return Vec(); }
  virtual void set_state(const Vec& z, int nv) { StateIn(z).done(); }
};

}  // namespace impedance_lab

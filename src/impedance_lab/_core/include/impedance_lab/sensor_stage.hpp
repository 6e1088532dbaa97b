// One stage of the force sensor (environment/sensors/sensor.py): the loop applies the stages in
// order to the true force at each sample k. Random stages carry their draws, tabulated by the
// Python stage from its own seeded generator.
#pragma once

#include "impedance_lab/state.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

class SensorStage {
 public:
  virtual ~SensorStage() = default;
  virtual void reset() {}
  // The reading at sample k of the force f [N], world axes.
  virtual Vec3 measure(int k, const Vec3& f) = 0;
  // Its memory between samples, as its Python twin's state_fields() (state.hpp); none by default.
  virtual Vec state() const { return Vec(); }
  virtual void set_state(const Vec& z) { StateIn(z).done(); }
  // The samples this stage needs tabulated (0: none).
  virtual Eigen::Index table_length() const { return 0; }
};

}  // namespace impedance_lab

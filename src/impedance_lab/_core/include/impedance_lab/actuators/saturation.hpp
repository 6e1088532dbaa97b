// actuators/saturation.py TorqueSaturation: τ clipped to ±τ_max per joint.
#pragma once

#include "impedance_lab/actuator_stage.hpp"

namespace impedance_lab {

struct TorqueSaturationOptions {
  Vec limit;  // τ_max [N·m], (nv,)
};

class TorqueSaturation : public ActuatorStage {
 public:
  explicit TorqueSaturation(const TorqueSaturationOptions& options);
  Vec apply(const Vec& tau) override;

 private:
  TorqueSaturationOptions o_;
};

}  // namespace impedance_lab

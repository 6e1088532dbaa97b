// environment/sensors/saturation.py Saturation: f clipped to ±limit.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct SensorSaturationOptions {
  double limit = 0.0;  // [N]
};

class SensorSaturation : public SensorStage {
 public:
  explicit SensorSaturation(const SensorSaturationOptions& options);
  Vec3 measure(int k, const Vec3& f) override;

 private:
  SensorSaturationOptions o_;
};

}  // namespace impedance_lab

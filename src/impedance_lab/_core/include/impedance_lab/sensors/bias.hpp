// environment/sensors/bias.py Bias: f + b.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct BiasOptions {
  Vec3 value = Vec3::Zero();  // b [N]
};

class Bias : public SensorStage {
 public:
  explicit Bias(const BiasOptions& options);
  Vec3 measure(int k, const Vec3& f) override;

 private:
  BiasOptions o_;
};

}  // namespace impedance_lab

// environment/sensors/quantization.py Quantization: q round(f / q), half to even.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct QuantizationOptions {
  double step = 1.0;  // q [N]
};

class Quantization : public SensorStage {
 public:
  explicit Quantization(const QuantizationOptions& options);
  Vec3 measure(int k, const Vec3& f) override;

 private:
  QuantizationOptions o_;
};

}  // namespace impedance_lab

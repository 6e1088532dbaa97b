// environment/sensors/lowpass.py LowPass: y ← a y + (1 − a) u, settled on the first input.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct LowPassOptions {
  double a = 0.0;  // pole of the discrete filter [-]
};

class LowPass : public SensorStage {
 public:
  explicit LowPass(const LowPassOptions& options);
  void reset() override;
  Vec3 measure(int k, const Vec3& f) override;
  Vec state() const override;
  void set_state(const Vec& z) override;

 private:
  LowPassOptions o_;
  bool started_ = false;
  Vec3 y_, u_;
};

}  // namespace impedance_lab

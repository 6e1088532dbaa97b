// environment/sensors/delay.py Delay: the reading of d samples ago.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

#include "impedance_lab/delay_line.hpp"

namespace impedance_lab {

struct SensorDelayOptions {
  int samples = 0;  // d
};

class SensorDelay : public SensorStage {
 public:
  explicit SensorDelay(const SensorDelayOptions& options);
  void reset() override;
  Vec3 measure(int k, const Vec3& f) override;
  Vec state() const override;
  void set_state(const Vec& z) override;

 private:
  SensorDelayOptions o_;
  DelayLine<Vec3> line_;
};

}  // namespace impedance_lab

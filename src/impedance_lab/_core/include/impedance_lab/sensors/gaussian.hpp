// environment/sensors/gaussian.py GaussianSensor: f + N(0, σ²), drawn in Python.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct GaussianNoiseOptions {
  RowMat noise;          // the draws [N], one row per sample, (N + 1, 3)
  bool active = true;    // σ ≠ 0 (σ = 0 reads exactly)
};

class GaussianNoise : public SensorStage {
 public:
  explicit GaussianNoise(const GaussianNoiseOptions& options);
  Vec3 measure(int k, const Vec3& f) override;
  Eigen::Index table_length() const override { return o_.noise.rows(); }

 private:
  GaussianNoiseOptions o_;
};

}  // namespace impedance_lab

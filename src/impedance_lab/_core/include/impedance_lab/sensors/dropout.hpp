// environment/sensors/dropout.py Dropout: a lost reading repeats the last one.
#pragma once

#include "impedance_lab/sensor_stage.hpp"

namespace impedance_lab {

struct DropoutOptions {
  double probability = 0.0;  // p of losing a reading [-]
  Vec uniform;               // the stage's uniform draws, one per sample, (N + 1,)
};

class Dropout : public SensorStage {
 public:
  explicit Dropout(const DropoutOptions& options);
  void reset() override;
  Vec3 measure(int k, const Vec3& f) override;
  Vec state() const override;
  void set_state(const Vec& z) override;
  Eigen::Index table_length() const override { return o_.uniform.size(); }
  int lost() const { return lost_; }  // readings lost after the first

 private:
  DropoutOptions o_;
  bool started_ = false;
  int lost_ = 0;
  Vec3 last_;
};

}  // namespace impedance_lab

// actuators/rate_limit.py RateLimit: |Δτ| ≤ ρ T_s per period; the first command passes.
#pragma once

#include "impedance_lab/actuator_stage.hpp"

namespace impedance_lab {

struct RateLimitOptions {
  Vec rate;         // ρ [N·m/s], (nv,)
  double dt = 0.0;  // the stage's period T_s [s]
};

class RateLimit : public ActuatorStage {
 public:
  explicit RateLimit(const RateLimitOptions& options);
  void reset() override;
  Vec apply(const Vec& tau) override;
  Vec state(int nv) const override;
  void set_state(const Vec& z, int nv) override;

 private:
  RateLimitOptions o_;
  bool started_ = false;
  Vec last_;
};

}  // namespace impedance_lab

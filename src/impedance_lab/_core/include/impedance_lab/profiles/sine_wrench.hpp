// environment/disturbances/sine.py SineWrench: w(t) = a sin(ω t + φ) for t ≥ t₀, 0 before.
#pragma once

#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct SineWrenchOptions {
  Vec3 amplitude = Vec3::Zero();  // a [N | N·m], world axes
  double omega = 0.0;             // ω = 2π f [rad/s], as Python computes it
  double phase = 0.0;             // φ [rad]
  double start = 0.0;             // t₀ [s]
};

class SineWrench : public WrenchProfile {
 public:
  explicit SineWrench(const SineWrenchOptions& options);
  Vec3 value(double t, Eigen::Index row, int j) const override;

 private:
  SineWrenchOptions o_;
};

}  // namespace impedance_lab

// environment/disturbances/step.py StepWrench: w(t) = value for start ≤ t < end, 0 otherwise.
#pragma once

#include <limits>

#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct StepWrenchOptions {
  Vec3 value = Vec3::Zero();  // [N | N·m], world axes
  double start = 0.0;         // [s]
  double end = std::numeric_limits<double>::infinity();  // [s]; inf: never back to zero
};

class StepWrench : public WrenchProfile {
 public:
  explicit StepWrench(const StepWrenchOptions& options) : o_(options) {}
  Vec3 value(double t, Eigen::Index row, int j) const override;

 private:
  StepWrenchOptions o_;
};

}  // namespace impedance_lab

// environment/disturbances/constant.py ConstantWrench: w(t) = value.
#pragma once

#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct ConstantWrenchOptions {
  Vec3 value = Vec3::Zero();  // [N | N·m], world axes
};

class ConstantWrench : public WrenchProfile {
 public:
  explicit ConstantWrench(const ConstantWrenchOptions& options) : o_(options) {}
  Vec3 value(double t, Eigen::Index row, int j) const override;

 private:
  ConstantWrenchOptions o_;
};

}  // namespace impedance_lab

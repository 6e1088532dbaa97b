#include "impedance_lab/actuators/saturation.hpp"

namespace impedance_lab {

TorqueSaturation::TorqueSaturation(const TorqueSaturationOptions& options) : o_(options) {}

Vec TorqueSaturation::apply(const Vec& tau) {
  require(tau.size() == o_.limit.size(), "torque saturation needs one limit per joint");
  return tau.cwiseMax(-o_.limit).cwiseMin(o_.limit);
}

}  // namespace impedance_lab

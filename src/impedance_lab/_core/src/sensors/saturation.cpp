#include "impedance_lab/sensors/saturation.hpp"

namespace impedance_lab {

SensorSaturation::SensorSaturation(const SensorSaturationOptions& options) : o_(options) {}

Vec3 SensorSaturation::measure(int, const Vec3& f) {
  return f.cwiseMax(-o_.limit).cwiseMin(o_.limit);
}

}  // namespace impedance_lab

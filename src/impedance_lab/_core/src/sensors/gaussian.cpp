#include "impedance_lab/sensors/gaussian.hpp"

namespace impedance_lab {

GaussianNoise::GaussianNoise(const GaussianNoiseOptions& options) : o_(options) {
  require(o_.noise.cols() == 3, "gaussian noise must be (N + 1, 3)");
}

Vec3 GaussianNoise::measure(int k, const Vec3& f) {
  if (!o_.active) return f;
  require(k < o_.noise.rows(), "gaussian noise table too short");
  return f + o_.noise.row(k).transpose();
}

}  // namespace impedance_lab

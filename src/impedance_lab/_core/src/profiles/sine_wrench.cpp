#include "impedance_lab/profiles/sine_wrench.hpp"

#include <cmath>

namespace impedance_lab {

SineWrench::SineWrench(const SineWrenchOptions& options) : o_(options) {
  require(o_.omega >= 0.0, "sine wrench: frequency must be >= 0");
}

Vec3 SineWrench::value(double t, Eigen::Index, int) const {
  if (t < o_.start) return Vec3::Zero();
  return o_.amplitude * std::sin(o_.omega * t + o_.phase);
}

}  // namespace impedance_lab

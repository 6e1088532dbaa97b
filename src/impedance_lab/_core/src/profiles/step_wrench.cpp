#include "impedance_lab/profiles/step_wrench.hpp"

namespace impedance_lab {

Vec3 StepWrench::value(double t, Eigen::Index, int) const {
  return (o_.start <= t && t < o_.end) ? o_.value : Vec3::Zero();
}

}  // namespace impedance_lab

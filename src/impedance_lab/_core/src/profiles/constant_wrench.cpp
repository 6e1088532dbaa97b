#include "impedance_lab/profiles/constant_wrench.hpp"

namespace impedance_lab {

Vec3 ConstantWrench::value(double, Eigen::Index, int) const { return o_.value; }

}  // namespace impedance_lab

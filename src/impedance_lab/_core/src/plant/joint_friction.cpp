#include "impedance_lab/plant/joint_friction.hpp"

namespace impedance_lab {

JointFriction::JointFriction(const JointFrictionOptions& options) : o_(options) {
  require(o_.viscous.size() == o_.coulomb.size(), "joint friction: viscous and coulomb sizes");
}

void JointFriction::add(const Vec& v, Vec& tau) const {
  require(v.size() == o_.viscous.size(), "joint friction needs one value per joint");
  const Vec slip = (v.array() * v.array() + o_.slip_speed * o_.slip_speed).sqrt().matrix();
  tau = tau + ((-o_.viscous.array()) * v.array() - o_.coulomb.array() * v.array() / slip.array())
                  .matrix();
}

}  // namespace impedance_lab

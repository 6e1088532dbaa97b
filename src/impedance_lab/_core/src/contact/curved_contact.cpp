#include "impedance_lab/contact/curved_contact.hpp"

#include <cmath>

namespace impedance_lab {

CurvedContact::CurvedContact(const CurvedContactOptions& options) : c_(options) {
  require(c_.stiffness_stage.cols() == 3, "stiffness_stage must be (N·substeps, 3)");
}

void CurvedContact::at_sample(int k) {
  require(k < c_.stiffness_sample.size(), "stiffness table too short");
  K_ = c_.stiffness_sample[k];
}

void CurvedContact::at_stage(Eigen::Index row, int j) {
  require(row < c_.stiffness_stage.rows(), "stiffness stage table too short");
  K_ = c_.stiffness_stage(row, j);
}

// Surface.normal_force, friction_on_robot and force_on_robot.
ContactForce CurvedContact::force(const Vec3& p, const Vec3& v) const {
  ContactForce out;
  const double delta = -signed_distance(p);  // [m]
  if (delta <= 0.0) return out;
  const Vec3 n = normal_at(p);
  const double delta_dot = -(n[0] * v[0] + n[1] * v[1] + n[2] * v[2]);  // [m/s]
  const double fn = K_ * delta + c_.damping * delta_dot;
  if (!(fn > 0.0)) return out;
  out.normal = fn;
  if (c_.friction != 0.0) {
    const Vec3 v_t = v - n.dot(v) * n;  // slip velocity [m/s]
    const double scale = c_.friction * fn / std::sqrt(v_t.dot(v_t) + c_.slip_speed * c_.slip_speed);
    out.friction = -scale * v_t;
  }
  out.on_robot = fn * n + out.friction;
  return out;
}

}  // namespace impedance_lab

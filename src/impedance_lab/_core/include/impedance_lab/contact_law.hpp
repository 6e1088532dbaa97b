// The contact law between the tool and the environment (environment/wall.py): the force at a
// tool point and velocity, at the instant the plant last selected (a sample, or one of the
// three times of an RK4 stage). Any surface (a plane, a sphere, a cylinder: a normal that
// turns) implements it; the plant only asks for the force.
#pragma once

#include "impedance_lab/types.hpp"

namespace impedance_lab {

struct ContactForce {
  double normal = 0.0;          // f_n, along the surface normal, on the environment [N]
  Vec3 on_robot = Vec3::Zero();  // f_n n + f_t, what the surface applies to the robot [N]
  Vec3 friction = Vec3::Zero();  // f_t, its tangential part [N]
};

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  // Select the instant: sample k (t = k T_s), or stage j (0: t_i, 1: t_i + h/2, 2: t_i + h)
  // of RK4 substep `row` (row = k·substeps + i).
  virtual void at_sample(int k) = 0;
  virtual void at_stage(Eigen::Index row, int j) = 0;
  // The force at tool point p [m] moving with velocity v [m/s], at the selected instant.
  virtual ContactForce force(const Vec3& p, const Vec3& v) const = 0;
  // Whether the law has a tangential part to log (f_friction).
  virtual bool logs_friction() const { return false; }
  // Whether the normal depends on the contact point (a curved surface): the outer loop then
  // takes S from normal_at(p) every period (outer_loop.py HybridImpedance.turn).
  virtual bool turning() const { return false; }
  // Outward unit normal at the surface point nearest p [m] (a plane: its constant normal).
  virtual Vec3 normal_at(const Vec3& /*p*/) const { return Vec3::Zero(); }
};

}  // namespace impedance_lab

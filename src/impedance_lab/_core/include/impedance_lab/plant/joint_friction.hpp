// simulation/plant.py JointFriction: τ_f = −b q̇ − τ_c q̇ / sqrt(q̇² + ω_s²).
#pragma once

#include "impedance_lab/joint_force.hpp"

namespace impedance_lab {

struct JointFrictionOptions {
  Vec viscous;              // b [N·m·s/rad], (nv,)
  Vec coulomb;              // τ_c [N·m], (nv,)
  double slip_speed = 0.0;  // ω_s [rad/s]
};

class JointFriction : public JointForce {
 public:
  explicit JointFriction(const JointFrictionOptions& options);
  void add(const Vec& v, Vec& tau) const override;

 private:
  JointFrictionOptions o_;
};

}  // namespace impedance_lab

// environment/surfaces/surface.py Surface: eq. 3 along the local normal of a curved surface,
// δ = −s(p), δ̇ = −n(p)·ṗ, f_n = K_e(t) δ + B_e δ̇ (unilateral), regularized Coulomb friction
// in the tangent plane. A kind (sphere, cylinder) gives s(p) and n(p); K_e(t) arrives
// tabulated at the samples and at the RK4 stage times.
#pragma once

#include "impedance_lab/contact_law.hpp"

namespace impedance_lab {

struct CurvedContactOptions {
  double damping = 0.0;      // B_e [N·s/m]
  Vec stiffness_sample;      // K_e(k T_s) [N/m], (N + 1,)
  RowMat stiffness_stage;    // K_e at t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)
  double friction = 0.0;     // Coulomb μ [-]
  double slip_speed = 1e-3;  // v_s of the regularized friction law [m/s]
};

class CurvedContact : public ContactLaw {
 public:
  explicit CurvedContact(const CurvedContactOptions& options);
  void at_sample(int k) override;
  void at_stage(Eigen::Index row, int j) override;
  ContactForce force(const Vec3& p, const Vec3& v) const override;
  bool logs_friction() const override { return true; }
  bool turning() const override { return true; }
  // s(p) [m]: positive outside the material (the robot's side).
  virtual double signed_distance(const Vec3& p) const = 0;

 private:
  CurvedContactOptions c_;
  double K_ = 0.0;  // K_e at the selected instant [N/m]
};

}  // namespace impedance_lab

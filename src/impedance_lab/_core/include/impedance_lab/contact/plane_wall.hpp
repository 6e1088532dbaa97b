// environment/wall.py Wall: the plane of eq. 3, f_n = K_e(t) δ + B_e δ̇ (unilateral), with a
// moving surface r(t), steps and gaps along it, and regularized Coulomb friction. K_e(t) and
// r(t), ṙ(t) arrive tabulated at the samples and at the RK4 stage times.
#pragma once

#include "impedance_lab/contact_law.hpp"

namespace impedance_lab {

struct PlaneWallOptions {
  Vec3 normal = Vec3::UnitX();  // outward unit normal n
  double offset = 0.0;          // n·point [m]
  double damping = 0.0;         // B_e [N·s/m]
  Vec stiffness_sample;         // K_e(k T_s) [N/m], (N + 1,)
  RowMat stiffness_stage;       // K_e at t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)
  bool plain = true;            // fixed, flat, frictionless: eq. 3 exactly as printed
  Vec3 point = Vec3::Zero();    // a point of the surface [m]
  double friction = 0.0;        // Coulomb μ [-]
  double slip_speed = 1e-3;     // v_s of the regularized friction law [m/s]
  RowMat feature_along;         // unit tangent of each step or gap, (F, 3)
  Vec feature_start, feature_end;  // its band along the tangent [m], (F,)
  Vec feature_depth;            // extra depth [m]; NaN: a gap (no surface), (F,)
  RowMat retreat_sample;        // (r, ṙ) at the samples [m, m/s], (N + 1, 2); empty: fixed
  RowMat retreat_stage;         // (r, ṙ) at the three stage times, (N·substeps, 6)
};

class PlaneWall : public ContactLaw {
 public:
  explicit PlaneWall(const PlaneWallOptions& options);
  void at_sample(int k) override;
  void at_stage(Eigen::Index row, int j) override;
  ContactForce force(const Vec3& p, const Vec3& v) const override;
  bool logs_friction() const override { return !o_.plain; }

 private:
  double feature_depth(const Vec3& p) const;  // first band containing p (NaN: a gap)
  Vec3 friction_on_robot(double fn, const Vec3& v) const;
  PlaneWallOptions o_;
  double K_ = 0.0, r_ = 0.0, rdot_ = 0.0;  // the selected instant
};

}  // namespace impedance_lab

// environment/surfaces/cylinder.py CylinderSurface: a solid infinite cylinder, with
// r = (p − a) − ((p − a)·u) u: s(p) = |r| − R, n(p) = r/|r| (`side` on the axis itself).
#pragma once

#include "impedance_lab/contact/curved_contact.hpp"

namespace impedance_lab {

struct CylinderContactOptions : CurvedContactOptions {
  Vec3 point = Vec3::Zero();   // a, a point of the axis [m]
  Vec3 axis = Vec3::UnitZ();   // u, unit axis direction
  double radius = 1.0;         // R [m]
  Vec3 side = Vec3::UnitX();   // a unit vector normal to u (the normal on the axis)
};

class CylinderContact : public CurvedContact {
 public:
  explicit CylinderContact(const CylinderContactOptions& options);
  double signed_distance(const Vec3& p) const override;
  Vec3 normal_at(const Vec3& p) const override;

 private:
  Vec3 radial(const Vec3& p) const;
  Vec3 point_, axis_, side_;
  double radius_;
};

}  // namespace impedance_lab

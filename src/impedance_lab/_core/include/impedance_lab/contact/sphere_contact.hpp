// environment/surfaces/sphere.py SphereSurface: a solid ball, s(p) = |p − c| − R,
// n(p) = (p − c)/|p − c| (+z at the center), the contact law of CurvedContact.
#pragma once

#include "impedance_lab/contact/curved_contact.hpp"

namespace impedance_lab {

struct SphereContactOptions : CurvedContactOptions {
  Vec3 center = Vec3::Zero();  // c [m]
  double radius = 1.0;         // R [m]
};

class SphereContact : public CurvedContact {
 public:
  explicit SphereContact(const SphereContactOptions& options);
  double signed_distance(const Vec3& p) const override;
  Vec3 normal_at(const Vec3& p) const override;

 private:
  Vec3 center_;
  double radius_;
};

}  // namespace impedance_lab

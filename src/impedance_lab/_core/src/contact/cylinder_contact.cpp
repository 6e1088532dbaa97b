#include "impedance_lab/contact/cylinder_contact.hpp"

#include <cmath>

namespace impedance_lab {

CylinderContact::CylinderContact(const CylinderContactOptions& options)
    : CurvedContact(options), point_(options.point), axis_(options.axis), side_(options.side),
      radius_(options.radius) {
  require(radius_ > 0.0, "the cylinder's radius must be positive");
  require(std::abs(axis_.norm() - 1.0) < 1e-12, "the cylinder's axis must be a unit vector");
}

Vec3 CylinderContact::radial(const Vec3& p) const {
  const Vec3 a = p - point_;
  return a - a.dot(axis_) * axis_;
}

double CylinderContact::signed_distance(const Vec3& p) const {
  const Vec3 r = radial(p);
  return std::sqrt(r.dot(r)) - radius_;
}

Vec3 CylinderContact::normal_at(const Vec3& p) const {
  const Vec3 r = radial(p);
  const double norm = std::sqrt(r.dot(r));
  if (norm == 0.0) return side_;
  return r / norm;
}

}  // namespace impedance_lab

#include "impedance_lab/contact/sphere_contact.hpp"

#include <cmath>

namespace impedance_lab {

SphereContact::SphereContact(const SphereContactOptions& options)
    : CurvedContact(options), center_(options.center), radius_(options.radius) {
  require(radius_ > 0.0, "the sphere's radius must be positive");
}

double SphereContact::signed_distance(const Vec3& p) const {
  const Vec3 r = p - center_;
  return std::sqrt(r.dot(r)) - radius_;
}

Vec3 SphereContact::normal_at(const Vec3& p) const {
  const Vec3 r = p - center_;
  const double norm = std::sqrt(r.dot(r));
  if (norm == 0.0) return Vec3::UnitZ();
  return r / norm;
}

}  // namespace impedance_lab

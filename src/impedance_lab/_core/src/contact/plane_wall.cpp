#include "impedance_lab/contact/plane_wall.hpp"

#include <cmath>

namespace impedance_lab {

PlaneWall::PlaneWall(const PlaneWallOptions& options) : o_(options) {
  require(o_.stiffness_stage.cols() == 3, "stiffness_stage must be (N·substeps, 3)");
  const auto F = o_.feature_start.size();
  require(o_.feature_along.rows() == F && o_.feature_end.size() == F &&
              o_.feature_depth.size() == F && (F == 0 || o_.feature_along.cols() == 3),
          "wall features need matching along (F, 3), start, end and depth (F,)");
  require(o_.retreat_sample.rows() == 0 ||
              (o_.retreat_sample.cols() == 2 && o_.retreat_stage.cols() == 6 &&
               o_.retreat_stage.rows() == o_.stiffness_stage.rows()),
          "wall retreat tables must be (N + 1, 2) and (N·substeps, 6)");
}

void PlaneWall::at_sample(int k) {
  require(k < o_.stiffness_sample.size(), "stiffness table too short");
  K_ = o_.stiffness_sample[k];
  const bool moving = o_.retreat_sample.rows() > 0;
  r_ = moving ? o_.retreat_sample(k, 0) : 0.0;
  rdot_ = moving ? o_.retreat_sample(k, 1) : 0.0;
}

void PlaneWall::at_stage(Eigen::Index row, int j) {
  require(row < o_.stiffness_stage.rows(), "stiffness stage table too short");
  K_ = o_.stiffness_stage(row, j);
  const bool moving = o_.retreat_stage.rows() > 0;
  r_ = moving ? o_.retreat_stage(row, 2 * j) : 0.0;
  rdot_ = moving ? o_.retreat_stage(row, 2 * j + 1) : 0.0;
}

double PlaneWall::feature_depth(const Vec3& p) const {
  for (Eigen::Index f = 0; f < o_.feature_start.size(); ++f) {
    const double along = o_.feature_along.row(f).dot((p - o_.point).transpose());
    if (o_.feature_start[f] <= along && along <= o_.feature_end[f]) return o_.feature_depth[f];
  }
  return 0.0;
}

// Wall.friction_on_robot: f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²), v_t the slip velocity.
Vec3 PlaneWall::friction_on_robot(double fn, const Vec3& v) const {
  if (o_.friction == 0.0 || fn <= 0.0) return Vec3::Zero();
  const Vec3 v_t = v - o_.normal.dot(v) * o_.normal;  // [m/s]
  const double scale = o_.friction * fn / std::sqrt(v_t.dot(v_t) + o_.slip_speed * o_.slip_speed);
  return -scale * v_t;
}

// Wall.normal_force: δ = n·(point − p) − r(t) − h(p), δ̇ = −n·ṗ − ṙ(t); then f_n n + f_t.
ContactForce PlaneWall::force(const Vec3& p, const Vec3& v) const {
  ContactForce out;
  const Vec3& n = o_.normal;
  double delta = o_.offset - (n[0] * p[0] + n[1] * p[1] + n[2] * p[2]);  // [m]
  if (!o_.plain) {
    const double depth = feature_depth(p);
    if (std::isnan(depth)) return out;  // a gap: no surface under the tool
    delta = delta - r_ - depth;
  }
  if (delta <= 0.0) return out;
  const double delta_dot = -(n[0] * v[0] + n[1] * v[1] + n[2] * v[2]) - rdot_;  // [m/s]
  const double fn = K_ * delta + o_.damping * delta_dot;
  if (!(fn > 0.0)) return out;
  out.normal = fn;
  out.friction = friction_on_robot(fn, v);
  out.on_robot = fn * n + out.friction;
  return out;
}

}  // namespace impedance_lab

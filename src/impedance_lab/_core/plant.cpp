// The simulated plant (see model.hpp): ABA, the contact law of eq. 3 and RK4.
#include <cmath>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/frames.hpp>

#include "model.hpp"

namespace impedance_lab {
namespace detail {

namespace {
constexpr auto kLWA = pin::LOCAL_WORLD_ALIGNED;
}  // namespace

Plant::Plant(const RobotSpec& spec, const Settings& settings)
    : s(settings), model(build_model(spec, true)), data(model), fid(model.getFrameId("tool")),
      nv(model.nv), J6(pin::Data::Matrix6x::Zero(6, model.nv)),
      normal(settings.has_wall ? Vec3(settings.normal) : Vec3::Zero()) {}


Instant Plant::at_sample(int k) const {
  const bool moving = s.retreat_sample.rows() > 0;
  return {s.stiffness_sample[k], moving ? s.retreat_sample(k, 0) : 0.0,
          moving ? s.retreat_sample(k, 1) : 0.0};
}

Instant Plant::at_stage(Eigen::Index row, int j) const {
  const bool moving = s.retreat_stage.rows() > 0;
  return {s.stiffness_stage(row, j), moving ? s.retreat_stage(row, 2 * j) : 0.0,
          moving ? s.retreat_stage(row, 2 * j + 1) : 0.0};
}

// Wall.normal_force, general law: δ = n·(point − p) − r(t) − h(p), δ̇ = −n·ṗ − ṙ(t).
double Plant::normal_force(const Instant& e, const Vec3& p, const Vec3& vel) const {
  double depth = 0.0;  // Wall.feature_depth: the first band containing p
  for (Eigen::Index f = 0; f < s.feature_start.size(); ++f) {
    const double along = s.feature_along.row(f).dot((p - Vec3(s.point)).transpose());
    if (s.feature_start[f] <= along && along <= s.feature_end[f]) {
      depth = s.feature_depth[f];
      break;
    }
  }
  if (std::isnan(depth)) return 0.0;  // a gap: no surface under the tool
  const double delta = s.offset - normal.dot(p) - e.r - depth;  // [m]
  if (delta <= 0.0) return 0.0;
  const double delta_dot =
      -(normal[0] * vel[0] + normal[1] * vel[1] + normal[2] * vel[2]) - e.rdot;  // [m/s]
  const double force = e.K * delta + s.wall_damping * delta_dot;
  return force > 0.0 ? force : 0.0;
}

// Wall.friction_on_robot: f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²), v_t the slip velocity.
Vec3 Plant::friction_on_robot(double fn, const Vec3& vel) const {
  if (s.friction == 0.0 || fn <= 0.0) return Vec3::Zero();
  const Vec3 v_t = vel - normal.dot(vel) * normal;  // [m/s]
  const double scale = s.friction * fn / std::sqrt(v_t.dot(v_t) + s.slip_speed * s.slip_speed);
  return -scale * v_t;
}

Vec Plant::acceleration(const Instant& e, const Vec& q, const Vec& v, const Vec& tau_held) {
  Vec tau = tau_held;
  if (s.has_joint_friction) {
    const Vec slip = (v.array() * v.array() + s.friction_slip_speed * s.friction_slip_speed)
                         .sqrt()
                         .matrix();
    tau = tau + ((-s.friction_viscous.array()) * v.array() -
                 s.friction_coulomb.array() * v.array() / slip.array())
                    .matrix();
  }
  if (s.has_wall && s.wall_plain) {
    pin::computeFrameJacobian(model, data, q, fid, kLWA, J6);
    const double delta = s.offset - normal.dot(data.oMf[fid].translation());
    if (delta > 0.0) {  // in contact: eq. 3 with δ̇ = −nᵀ J q̇
      const Vec Jn = J6.topRows(3).transpose() * normal;  // nᵀ J_lin [m/rad], (nv,)
      const double fn = e.K * delta - s.wall_damping * Jn.dot(v);  // [N]
      if (fn > 0.0) tau = tau + fn * Jn;                            // Jᵀ(f_n n) [N·m]
    }
  } else if (s.has_wall) {  // moving, stepped or with friction: the general law
    pin::computeFrameJacobian(model, data, q, fid, kLWA, J6);
    const Vec3 p = data.oMf[fid].translation();
    const Vec3 vel = J6.topRows(3) * v;
    const double fn = normal_force(e, p, vel);
    if (fn != 0.0) {
      const Vec3 force = fn * normal + friction_on_robot(fn, vel);  // f_n n + f_t [N]
      if ((force.array() != 0.0).any()) tau = tau + J6.topRows(3).transpose() * force;
    }
  }
  return aba(q, v, tau);
}

void Plant::step(int k, Vec& q, Vec& v, const Vec& tau) {
  const double h = s.dt / s.substeps;
  for (int i = 0; i < s.substeps; ++i) {
    const Eigen::Index row = static_cast<Eigen::Index>(k) * s.substeps + i;
    const Instant e0 = at_stage(row, 0), e1 = at_stage(row, 1), e2 = at_stage(row, 2);
    const Vec a1 = acceleration(e0, q, v, tau);
    const Vec q2 = q + 0.5 * h * v, v2 = v + 0.5 * h * a1;
    const Vec a2 = acceleration(e1, q2, v2, tau);
    const Vec q3 = q + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
    const Vec a3 = acceleration(e1, q3, v3, tau);
    const Vec q4 = q + h * v3, v4 = v + h * a3;
    const Vec a4 = acceleration(e2, q4, v4, tau);
    q = q + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
    v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
}

double Plant::contact(const Instant& e, const Vec& q, const Vec& dq, Vec3& f_env) {
  f_env.setZero();
  if (!s.has_wall) return 0.0;
  pin::computeFrameJacobian(model, data, q, fid, kLWA, J6);
  const Vec3 p = data.oMf[fid].translation();
  const Vec3 vel = J6.topRows(3) * dq;
  if (!s.wall_plain) {
    const double fn = normal_force(e, p, vel);
    f_env = -(fn * normal + friction_on_robot(fn, vel));
    return fn;
  }
  const double delta = s.offset - (normal[0] * p[0] + normal[1] * p[1] + normal[2] * p[2]);
  if (delta <= 0.0) return 0.0;
  const double delta_dot = -(normal[0] * vel[0] + normal[1] * vel[1] + normal[2] * vel[2]);
  double fn = e.K * delta + s.wall_damping * delta_dot;
  fn = fn > 0.0 ? fn : 0.0;
  f_env = -fn * normal;
  return fn;
}

Vec Plant::aba(const Vec& q, const Vec& v, const Vec& tau) {
  using CRef = Eigen::Ref<const Vec>;  // the argument type the pin library instantiates
  return pin::aba(model, data, CRef(q), CRef(v), CRef(tau), pin::Convention::LOCAL);
}

}  // namespace detail
}  // namespace impedance_lab

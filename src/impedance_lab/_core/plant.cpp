// The simulated plant (see model.hpp): ABA, the contact law of eq. 3 and RK4.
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


Vec Plant::acceleration(double K, const Vec& q, const Vec& v, const Vec& tau_held) {
  Vec tau = tau_held;
  if (s.has_joint_friction) {
    const Vec slip = (v.array() * v.array() + s.friction_slip_speed * s.friction_slip_speed)
                         .sqrt()
                         .matrix();
    tau = tau + ((-s.friction_viscous.array()) * v.array() -
                 s.friction_coulomb.array() * v.array() / slip.array())
                    .matrix();
  }
  if (s.has_wall) {
    pin::computeFrameJacobian(model, data, q, fid, kLWA, J6);
    const double delta = s.offset - normal.dot(data.oMf[fid].translation());
    if (delta > 0.0) {  // in contact: eq. 3 with δ̇ = −nᵀ J q̇
      const Vec Jn = J6.topRows(3).transpose() * normal;  // nᵀ J_lin [m/rad], (nv,)
      const double fn = K * delta - s.wall_damping * Jn.dot(v);  // [N]
      if (fn > 0.0) tau = tau + fn * Jn;                          // Jᵀ(f_n n) [N·m]
    }
  }
  return aba(q, v, tau);
}


void Plant::step(int k, Vec& q, Vec& v, const Vec& tau) {
  const double h = s.dt / s.substeps;
  for (int i = 0; i < s.substeps; ++i) {
    const auto K = s.stiffness_stage.row(static_cast<Eigen::Index>(k) * s.substeps + i);
    const Vec a1 = acceleration(K[0], q, v, tau);
    const Vec q2 = q + 0.5 * h * v, v2 = v + 0.5 * h * a1;
    const Vec a2 = acceleration(K[1], q2, v2, tau);
    const Vec q3 = q + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
    const Vec a3 = acceleration(K[1], q3, v3, tau);
    const Vec q4 = q + h * v3, v4 = v + h * a3;
    const Vec a4 = acceleration(K[2], q4, v4, tau);
    q = q + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
    v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
}


double Plant::contact(double K, const Vec& q, const Vec& dq, Vec3& f_env) {
  f_env.setZero();
  if (!s.has_wall) return 0.0;
  pin::computeFrameJacobian(model, data, q, fid, kLWA, J6);
  const Vec3 p = data.oMf[fid].translation();
  const Vec3 vel = J6.topRows(3) * dq;
  const double delta = s.offset - (normal[0] * p[0] + normal[1] * p[1] + normal[2] * p[2]);
  if (delta <= 0.0) return 0.0;
  const double delta_dot = -(normal[0] * vel[0] + normal[1] * vel[1] + normal[2] * vel[2]);
  double fn = K * delta + s.wall_damping * delta_dot;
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

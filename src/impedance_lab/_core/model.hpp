// Internal to the compiled engine: the robot and plant of engine.cpp, split over translation
// units (robot.cpp, regressor.cpp, plant.cpp) so that the build uses both cores.
#pragma once

#include <pinocchio/multibody.hpp>

#include "engine.hpp"

namespace impedance_lab {
namespace detail {

namespace pin = pinocchio;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// The Pinocchio model of a RobotSpec, with gravity or without (robot.cpp).
pin::Model build_model(const RobotSpec& spec, bool with_gravity);

// Jl(φ)⁻¹ = Jlog3(exp3(φ))ᵀ, the inverse left Jacobian of SO(3) (robot/model.py _jl_inv).
Mat3 jl_inv(const Vec3& phi);

// A robot as the controller sees it: model.py RobotModel.kinematics and task_difference.
struct Robot {
  const RobotSpec& spec;
  pin::Model model, model0;  // with gravity, and its gravity-free twin (inertial regressor)
  pin::Data data, data0;
  pin::FrameIndex fid;
  int nv, nl, na, n;
  pin::Data::Matrix6x J6, dJ6;
  Mat3 R_ref_T;

  explicit Robot(const RobotSpec& s);
  // Task x, J, J̇ at (q, q̇) in one Pinocchio pass (RobotModel.kinematics).
  void kinematics(const Vec& q, const Vec& dq, Vec& x, Mat& J, Mat& dJ);
  // a ⊖ b: geodesic on the rotational rows when all three are tasks.
  Vec difference(const Vec& a, const Vec& b) const;
  // Y₀(q, v+w, 2a) − Y₀(q, v−w, −2a) = 4 (M a + C(q, v) w), gravity off (regressor.cpp).
  Mat inertial_regressor(const Vec& q, const Vec& v, const Vec& w, const Vec& a);
  // The gravity regressor Y(q, 0, 0) (regressor.cpp).
  Mat gravity_regressor(const Vec& q);
  // RNEA of the believed model (regressor.cpp).
  Vec rnea(const Vec& q, const Vec& dq, const Vec& ddq);
  // g(q), the gravity torque [N·m] (regressor.cpp).
  Vec gravity_torque(const Vec& q);
  // M(q), symmetric (CRBA), and C(q, q̇) (Pinocchio's Coriolis matrix) (regressor.cpp).
  Mat mass_matrix(const Vec& q);
  Mat coriolis_matrix(const Vec& q, const Vec& dq);
};

// The time-tabulated state of the environment at one instant: K_e(t) [N/m], r(t) [m], ṙ(t) [m/s].
struct Instant {
  double K, r, rdot;
};

// simulation/plant.py Plant: the arm of eq. 1 on the plain wall of eq. 3, RK4 with τ held
// (plant.cpp).
struct Plant {
  const Settings& s;
  pin::Model model;
  pin::Data data;
  pin::FrameIndex fid;
  int nv;
  pin::Data::Matrix6x J6;
  Vec3 normal;

  Plant(const RobotSpec& spec, const Settings& settings);
  // Plant.acceleration at the environment's instant `e`.
  Vec acceleration(const Instant& e, const Vec& q, const Vec& v, const Vec& tau_held);
  // Plant.step: `substeps` classic RK4 steps over T_s, stiffness from the stage table.
  void step(int k, Vec& q, Vec& v, const Vec& tau);
  // Plant.contact: |f_e| along −n [N] (eq. 3) and f_e in world axes, friction included.
  double contact(const Instant& e, const Vec& q, const Vec& dq, Vec3& f_env);
  // Wall.normal_force and Wall.friction_on_robot of the general wall.
  double normal_force(const Instant& e, const Vec3& p, const Vec3& vel) const;
  Vec3 friction_on_robot(double fn, const Vec3& vel) const;
  // The instants of sample k and of stage j (0: t_i, 1: t_i + h/2, 2: t_i + h) of substep row.
  Instant at_sample(int k) const;
  Instant at_stage(Eigen::Index row, int j) const;
  // ABA of the plant (for the probe).
  Vec aba(const Vec& q, const Vec& v, const Vec& tau);
};

}  // namespace detail
}  // namespace impedance_lab

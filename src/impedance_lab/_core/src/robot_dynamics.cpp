// impedance_lab::Robot's dynamics: regressors, RNEA, CRBA, Coriolis, gravity and ABA, in their
// own file; every algorithm here is the pin library's compiled instantiation (this file
// compiles to a few kB of calls), and CMakeLists.txt compiles src/robot*.cpp as one unit.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "pinocchio_instantiated.hpp"  // computeJointTorqueRegressor, the library's
#include "robot_impl.hpp"

namespace impedance_lab {

Mat Robot::inertial_regressor(const Vec& q, const Vec& v, const Vec& w, const Vec& a) {
  Impl& r = *impl_;
  Mat Yp = pin::computeJointTorqueRegressor(r.model0, r.data0, q, Vec(v + w), Vec(2.0 * a));
  const Mat& Ym = pin::computeJointTorqueRegressor(r.model0, r.data0, q, Vec(v - w), Vec(-2.0 * a));
  Yp -= Ym;
  Yp *= 0.25;
  return Yp;
}

Mat Robot::gravity_regressor(const Vec& q) {
  const Vec z = Vec::Zero(nv_);
  return pin::computeJointTorqueRegressor(impl_->model, impl_->data, q, z, z);
}

Vec Robot::rnea(const Vec& q, const Vec& dq, const Vec& ddq) {
  return pin::rnea(impl_->model, impl_->data, CRef(q), CRef(dq), CRef(ddq));
}

Mat Robot::mass_matrix(const Vec& q) {  // model.py mass_matrix: CRBA, upper triangle mirrored
  Mat M = pin::crba(impl_->model, impl_->data, CRef(q), pin::Convention::LOCAL);
  M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
  return M;
}

Vec Robot::gravity_torque(const Vec& q) {
  return pin::computeGeneralizedGravity(impl_->model, impl_->data, CRef(q));
}

Mat Robot::coriolis_matrix(const Vec& q, const Vec& dq) {
  return pin::computeCoriolisMatrix(impl_->model, impl_->data, CRef(q), CRef(dq));
}

Vec Robot::aba(const Vec& q, const Vec& v, const Vec& tau) {
  return pin::aba(impl_->model, impl_->data, CRef(q), CRef(v), CRef(tau), pin::Convention::LOCAL);
}

}  // namespace impedance_lab

// The regressors and RNEA of the controller's robot (see model.hpp), in their own translation
// unit: Pinocchio's regressor is the most expensive template to compile.
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "model.hpp"

namespace impedance_lab {
namespace detail {

Mat Robot::inertial_regressor(const Vec& q, const Vec& v, const Vec& w, const Vec& a) {
  Mat Yp = pin::computeJointTorqueRegressor(model0, data0, q, Vec(v + w), Vec(2.0 * a));
  const Mat& Ym = pin::computeJointTorqueRegressor(model0, data0, q, Vec(v - w), Vec(-2.0 * a));
  Yp -= Ym;
  Yp *= 0.25;
  return Yp;
}


Mat Robot::gravity_regressor(const Vec& q) {
  const Vec z = Vec::Zero(nv);
  return pin::computeJointTorqueRegressor(model, data, q, z, z);
}

Vec Robot::rnea(const Vec& q, const Vec& dq, const Vec& ddq) {
  using CRef = Eigen::Ref<const Vec>;  // the argument type the pin library instantiates
  return pin::rnea(model, data, CRef(q), CRef(dq), CRef(ddq));
}

Mat Robot::mass_matrix(const Vec& q) {  // model.py mass_matrix: CRBA, upper triangle mirrored
  using CRef = Eigen::Ref<const Vec>;
  Mat M = pin::crba(model, data, CRef(q), pin::Convention::LOCAL);
  M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
  return M;
}

Vec Robot::gravity_torque(const Vec& q) {
  using CRef = Eigen::Ref<const Vec>;
  return pin::computeGeneralizedGravity(model, data, CRef(q));
}

Mat Robot::coriolis_matrix(const Vec& q, const Vec& dq) {
  using CRef = Eigen::Ref<const Vec>;
  return pin::computeCoriolisMatrix(model, data, CRef(q), CRef(dq));
}

}  // namespace detail
}  // namespace impedance_lab

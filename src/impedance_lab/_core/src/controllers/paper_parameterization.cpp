// robot/parameters.py PaperParameterization: W = [Y_i R_i | Y_g R_g].
#include "impedance_lab/parameterization.hpp"

namespace impedance_lab {

PaperParameterization::PaperParameterization(RowMat map_inertial, RowMat map_gravity)
    : R_i_(std::move(map_inertial)), R_g_(std::move(map_gravity)) {
  require(R_i_.rows() == R_g_.rows(), "map_inertial and map_gravity need the same rows (10 nb)");
}

int PaperParameterization::size() const { return static_cast<int>(R_i_.cols() + R_g_.cols()); }

Mat PaperParameterization::regressor(Robot& robot, const Vec& q, const Vec& dq, const Vec& dq_r,
                                     const Vec& ddq_r) const {
  Mat W(robot.nv(), size());
  W.leftCols(R_i_.cols()) = robot.inertial_regressor(q, dq, dq_r, ddq_r) * R_i_;
  W.rightCols(R_g_.cols()) = robot.gravity_regressor(q) * R_g_;
  return W;
}

}  // namespace impedance_lab

// robot/parameters.py BaseParameterization: W = (Y_i + Y_g)[:, columns].
#include "impedance_lab/parameterization.hpp"

namespace impedance_lab {

BaseParameterization::BaseParameterization(IVec columns) : columns_(std::move(columns)) {
  require((columns_.array() >= 0).all(), "base parameter columns must be >= 0");
}

int BaseParameterization::size() const { return static_cast<int>(columns_.size()); }

Mat BaseParameterization::regressor(Robot& robot, const Vec& q, const Vec& dq, const Vec& dq_r,
                                    const Vec& ddq_r) const {
  Mat Y = robot.inertial_regressor(q, dq, dq_r, ddq_r);
  Y += robot.gravity_regressor(q);
  require(columns_.size() == 0 || columns_.maxCoeff() < Y.cols(), "base columns out of range");
  Mat W(robot.nv(), size());
  for (int c = 0; c < size(); ++c) W.col(c) = Y.col(columns_[c]);
  return W;
}

}  // namespace impedance_lab

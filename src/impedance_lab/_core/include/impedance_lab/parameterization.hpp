// robot/parameters.py: a linear parameterization W(q, q̇, q̇_r, q̈_r) p of the joint torque
// (eq. 16), for the IAC. Implementations: controllers/paper_parameterization.hpp and
// controllers/base_parameterization.hpp.
#pragma once

#include "impedance_lab/robot.hpp"

namespace impedance_lab {

class Parameterization {
 public:
  virtual ~Parameterization() = default;
  virtual int size() const = 0;  // m, the number of parameters
  // W, (nv, m).
  virtual Mat regressor(Robot& robot, const Vec& q, const Vec& dq, const Vec& dq_r,
                        const Vec& ddq_r) const = 0;
};

// The paper's 5-parameter set: W = [Y_i R_i | Y_g R_g].
class PaperParameterization : public Parameterization {
 public:
  PaperParameterization(RowMat map_inertial, RowMat map_gravity);
  int size() const override;
  Mat regressor(Robot& robot, const Vec& q, const Vec& dq, const Vec& dq_r,
                const Vec& ddq_r) const override;

 private:
  Mat R_i_, R_g_;  // (10 nb, m_i), (10 nb, m_g)
};

// Identified base parameters: W = (Y_i + Y_g)[:, columns].
class BaseParameterization : public Parameterization {
 public:
  explicit BaseParameterization(IVec columns);
  int size() const override;
  Mat regressor(Robot& robot, const Vec& q, const Vec& dq, const Vec& dq_r,
                const Vec& ddq_r) const override;

 private:
  IVec columns_;  // (m,)
};

}  // namespace impedance_lab

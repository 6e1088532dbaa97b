// Any other wrench profile (a user's plug-in, WrenchProfile.to_compiled): its values at the
// RK4 stage times, tabulated in Python.
#pragma once

#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct TabulatedWrenchOptions {
  RowMat stage;  // w at t_i, t_i + h/2, t_i + h: x y z per stage [N | N·m], (N·substeps, 9)
};

class TabulatedWrench : public WrenchProfile {
 public:
  explicit TabulatedWrench(const TabulatedWrenchOptions& options);
  Vec3 value(double t, Eigen::Index row, int j) const override;

 private:
  TabulatedWrenchOptions o_;
};

}  // namespace impedance_lab

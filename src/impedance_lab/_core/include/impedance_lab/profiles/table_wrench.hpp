// environment/disturbances/table.py TabulatedWrench: w(t) linear between (tᵢ, wᵢ), held at
// the end values outside (numpy.interp on each axis).
#pragma once

#include "impedance_lab/wrench_profile.hpp"

namespace impedance_lab {

struct TableWrenchOptions {
  Vec times;      // strictly increasing [s], (m,)
  RowMat values;  // w at those times [N | N·m], (m, 3)
};

class TableWrench : public WrenchProfile {
 public:
  explicit TableWrench(const TableWrenchOptions& options);
  Vec3 value(double t, Eigen::Index row, int j) const override;

 private:
  TableWrenchOptions o_;
};

}  // namespace impedance_lab

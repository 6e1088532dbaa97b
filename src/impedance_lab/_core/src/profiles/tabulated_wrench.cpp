#include "impedance_lab/profiles/tabulated_wrench.hpp"

namespace impedance_lab {

TabulatedWrench::TabulatedWrench(const TabulatedWrenchOptions& options) : o_(options) {
  require(o_.stage.cols() == 9, "tabulated wrench: stage table must be (N·substeps, 9)");
}

Vec3 TabulatedWrench::value(double, Eigen::Index row, int j) const {
  require(row < o_.stage.rows(), "tabulated wrench: stage table too short");
  return Vec3(o_.stage(row, 3 * j), o_.stage(row, 3 * j + 1), o_.stage(row, 3 * j + 2));
}

}  // namespace impedance_lab

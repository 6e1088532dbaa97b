// The Eigen types every part of the compiled engine shares. Units are SI throughout:
// [m], [rad], [s], [N], [N·m], [kg].
#pragma once

#include <Eigen/Core>

namespace impedance_lab {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IVec = Eigen::VectorXi;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// Turns a wrong size or value that slipped past Python's validation into a ValueError.
void require(bool ok, const char* what);

}  // namespace impedance_lab

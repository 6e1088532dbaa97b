#include "impedance_lab/profiles/table_wrench.hpp"

#include <algorithm>

namespace impedance_lab {

TableWrench::TableWrench(const TableWrenchOptions& options) : o_(options) {
  const auto m = o_.times.size();
  require(m >= 1 && o_.values.rows() == m && o_.values.cols() == 3,
          "table wrench: times (m,) and values (m, 3)");
  for (Eigen::Index i = 1; i < m; ++i) {
    require(o_.times[i] > o_.times[i - 1], "table wrench: times must be strictly increasing");
  }
}

Vec3 TableWrench::value(double t, Eigen::Index, int) const {
  const auto m = o_.times.size();
  if (!(t > o_.times[0])) return o_.values.row(0).transpose();
  if (!(t < o_.times[m - 1])) return o_.values.row(m - 1).transpose();
  // The segment [t_i, t_{i+1}) holding t, and numpy.interp's arithmetic on it.
  const double* begin = o_.times.data();
  const Eigen::Index i = std::upper_bound(begin, begin + m, t) - begin - 1;
  const double dt = o_.times[i + 1] - o_.times[i];
  Vec3 out;
  for (int a = 0; a < 3; ++a) {
    const double slope = (o_.values(i + 1, a) - o_.values(i, a)) / dt;
    out[a] = slope * (t - o_.times[i]) + o_.values(i, a);
  }
  return out;
}

}  // namespace impedance_lab

// state.py: a part's state as a flat vector, in the order and layout of its Python twin's
// state_fields() (a matrix row-major; memory that may be empty as a flag 1/0 then its values,
// zeros while empty), so the same part gives the same vector on both engines.
#pragma once

#include <vector>

#include "impedance_lab/types.hpp"

namespace impedance_lab {

class StateOut {
 public:
  void flag(bool held) { v_.push_back(held ? 1.0 : 0.0); }
  void zeros(Eigen::Index n) { v_.insert(v_.end(), static_cast<size_t>(n), 0.0); }
  template <typename M>
  void put(const M& a) {  // a vector, or a matrix row by row
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j) v_.push_back(a(i, j));
  }
  // Memory that may be empty: the flag, then its n values (zeros when empty).
  template <typename M>
  void maybe(bool held, const M& a, Eigen::Index n) {
    flag(held);
    if (held) put(a);
    else zeros(n);
  }
  Vec vector() const { return Eigen::Map<const Vec>(v_.data(), static_cast<Eigen::Index>(v_.size())); }

 private:
  std::vector<double> v_;
};

class StateIn {
 public:
  explicit StateIn(const Vec& z) : z_(z) {}
  double next() {
    require(i_ < z_.size(), "the state vector is too short for this part");
    return z_[i_++];
  }
  bool flag() { return next() > 0.5; }
  Vec vec(Eigen::Index n) {
    Vec out(n);
    for (Eigen::Index i = 0; i < n; ++i) out[i] = next();
    return out;
  }
  Mat mat(Eigen::Index r, Eigen::Index c) {
    Mat out(r, c);
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j) out(i, j) = next();
    return out;
  }
  Vec3 vec3() {
    Vec3 out;
    for (int i = 0; i < 3; ++i) out[i] = next();
    return out;
  }
  void done() const { require(i_ == z_.size(), "the state vector is too long for this part"); }

 private:
  const Vec& z_;
  Eigen::Index i_ = 0;
};

}  // namespace impedance_lab

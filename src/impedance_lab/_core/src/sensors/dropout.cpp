#include "impedance_lab/sensors/dropout.hpp"

namespace impedance_lab {

Dropout::Dropout(const DropoutOptions& options) : o_(options) {}

void Dropout::reset() {
  started_ = false;
  lost_ = 0;
}

Vec3 Dropout::measure(int k, const Vec3& f) {
  require(k < o_.uniform.size(), "dropout draws too short");
  const bool lost = o_.uniform[k] < o_.probability;
  if (!started_ || !lost) {
    last_ = f;
  } else {
    ++lost_;
  }
  started_ = true;
  return last_;
}

Vec Dropout::state() const {  // dropout.py state_fields: the flag, the reading held
  StateOut out;
  out.maybe(started_, last_, 3);
  return out.vector();
}

void Dropout::set_state(const Vec& z) {
  StateIn in(z);
  started_ = in.flag();
  last_ = in.vec3();
  in.done();
}

}  // namespace impedance_lab

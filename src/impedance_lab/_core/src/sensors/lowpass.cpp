#include "impedance_lab/sensors/lowpass.hpp"

namespace impedance_lab {

LowPass::LowPass(const LowPassOptions& options) : o_(options) {}

void LowPass::reset() { started_ = false; }

Vec3 LowPass::measure(int, const Vec3& f) {
  if (!started_) {
    y_ = f;
    u_ = f;
    started_ = true;
  } else {
    y_ = o_.a * y_ + (1.0 - o_.a) * u_;
    u_ = f;
  }
  return y_;
}

Vec LowPass::state() const {  // lowpass.py state_fields: the flag, y, u
  StateOut out;
  out.flag(started_);
  if (started_) {
    out.put(y_);
    out.put(u_);
  } else {
    out.zeros(6);
  }
  return out.vector();
}

void LowPass::set_state(const Vec& z) {
  StateIn in(z);
  started_ = in.flag();
  y_ = in.vec3();
  u_ = in.vec3();
  in.done();
}

}  // namespace impedance_lab

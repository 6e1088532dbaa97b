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

}  // namespace impedance_lab

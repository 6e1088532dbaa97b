#include "impedance_lab/sensors/quantization.hpp"

#include <cmath>

namespace impedance_lab {

Quantization::Quantization(const QuantizationOptions& options) : o_(options) {
  require(o_.step > 0.0, "a quantization step must be > 0");
}

Vec3 Quantization::measure(int, const Vec3& f) {
  Vec3 out;
  for (int j = 0; j < 3; ++j) out[j] = o_.step * std::nearbyint(f[j] / o_.step);
  return out;
}

}  // namespace impedance_lab

#include "impedance_lab/sensors/bias.hpp"

namespace impedance_lab {

Bias::Bias(const BiasOptions& options) : o_(options) {}

Vec3 Bias::measure(int, const Vec3& f) { return f + o_.value; }

}  // namespace impedance_lab

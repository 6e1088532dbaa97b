#include "impedance_lab/sensors/delay.hpp"

namespace impedance_lab {

SensorDelay::SensorDelay(const SensorDelayOptions& options) : o_(options), line_(options.samples) {
  require(o_.samples >= 0, "a sensor delay must be >= 0");
}

void SensorDelay::reset() { line_.reset(); }

Vec3 SensorDelay::measure(int, const Vec3& f) { return line_.push(f); }

Vec SensorDelay::state() const {
  StateOut out;
  line_.write_state(out, 3);
  return out.vector();
}

void SensorDelay::set_state(const Vec& z) {
  StateIn in(z);
  line_.read_state(in, 3);
  in.done();
}

}  // namespace impedance_lab

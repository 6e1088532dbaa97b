#include "impedance_lab/actuators/delay.hpp"

namespace impedance_lab {

CommandDelay::CommandDelay(const CommandDelayOptions& options)
    : o_(options), line_(options.samples) {
  require(o_.samples >= 0, "a command delay must be >= 0");
}

void CommandDelay::reset() { line_.reset(); }

Vec CommandDelay::apply(const Vec& tau) { return line_.push(tau); }

Vec CommandDelay::state(int nv) const {
  StateOut out;
  line_.write_state(out, nv);
  return out.vector();
}

void CommandDelay::set_state(const Vec& z, int nv) {
  StateIn in(z);
  line_.read_state(in, nv);
  in.done();
}

}  // namespace impedance_lab

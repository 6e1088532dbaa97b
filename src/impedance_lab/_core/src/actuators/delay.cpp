#include "impedance_lab/actuators/delay.hpp"

namespace impedance_lab {

CommandDelay::CommandDelay(const CommandDelayOptions& options)
    : o_(options), line_(options.samples) {
  require(o_.samples >= 0, "a command delay must be >= 0");
}

void CommandDelay::reset() { line_.reset(); }

Vec CommandDelay::apply(const Vec& tau) { return line_.push(tau); }

}  // namespace impedance_lab

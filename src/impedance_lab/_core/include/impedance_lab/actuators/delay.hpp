// actuators/delay.py CommandDelay: the command of d periods ago.
#pragma once

#include "impedance_lab/actuator_stage.hpp"
#include "impedance_lab/delay_line.hpp"

namespace impedance_lab {

struct CommandDelayOptions {
  int samples = 0;  // d
};

class CommandDelay : public ActuatorStage {
 public:
  explicit CommandDelay(const CommandDelayOptions& options);
  void reset() override;
  Vec apply(const Vec& tau) override;
  Vec state(int nv) const override;
  void set_state(const Vec& z, int nv) override;

 private:
  CommandDelayOptions o_;
  DelayLine<Vec> line_;
};

}  // namespace impedance_lab

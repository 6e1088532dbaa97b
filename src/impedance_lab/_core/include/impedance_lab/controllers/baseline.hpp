// controllers/baseline.py: resolved-acceleration inverse dynamics on the target.
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/redundancy.hpp"

namespace impedance_lab {

struct BaselineOptions {
  Vec Kp, Kv;            // [1/s²], [1/s], (n,)
  NullSpace null_space;
  double damping = 0.0;  // λ of damped least squares [m]
};

class Baseline : public Controller {
 public:
  Baseline(std::shared_ptr<Robot> robot, double dt, const BaselineOptions& options);
  Vec compute(const Sample& s, const Target& t) override;

 private:
  BaselineOptions o_;
  bool general_;
};

}  // namespace impedance_lab

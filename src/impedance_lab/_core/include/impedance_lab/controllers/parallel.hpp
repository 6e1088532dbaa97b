// controllers/parallel.py: x_F = K_F Δf + K_I ∫Δf added to the position error, inverse dynamics.
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"

namespace impedance_lab {

struct ParallelOptions {
  Vec Kp, Kd;             // [1/s²], [1/s], (n,)
  double KF = 0.0, KI = 0.0;  // K_F [m/N], K_I [m/(N·s)]
  Rule integral_rule = Rule::forward;  // ∫Δf (rule.hpp)
};

class Parallel : public Controller {
 public:
  Parallel(std::shared_ptr<Robot> robot, double dt, const ParallelOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  // rules.py: ∫Δf and (trapezoid) its previous Δf, as the Python law's state_fields().
  Vec state() const override { return integral_.state(); }
  void set_state(const Vec& z) override { integral_.set_state(z); }
  Vec states() const override;  // ‖∫Δf‖

 private:
  ParallelOptions o_;
  DiscreteIntegral integral_;
};

}  // namespace impedance_lab

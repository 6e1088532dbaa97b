// controllers/seraji_colbert.py: impedance whose reference shifts by k_p Δf + k_i ∫Δf.
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"

namespace impedance_lab {

struct SerajiColbertOptions {
  Vec K, D;                   // [N/m], [N·s/m], (n,)
  double kp = 0.0, ki = 0.0;  // [m/N], [m/(N·s)]
  Rule integral_rule = Rule::forward;  // ∫Δf (rule.hpp)
};

class SerajiColbert : public Controller {
 public:
  SerajiColbert(std::shared_ptr<Robot> robot, double dt, const SerajiColbertOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  // rules.py: ∫Δf and (trapezoid) its previous Δf, as the Python law's state_fields().
  Vec state() const override { return integral_.state(); }
  void set_state(const Vec& z) override { integral_.set_state(z); }
  Vec states() const override;  // ‖k_i ∫Δf‖

 private:
  SerajiColbertOptions o_;
  DiscreteIntegral integral_;
};

}  // namespace impedance_lab

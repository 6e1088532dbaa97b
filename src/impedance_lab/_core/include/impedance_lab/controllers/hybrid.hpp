// controllers/hybrid.py: Raibert–Craig hybrid force/position with Λ of the believed model.
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"

namespace impedance_lab {

struct HybridOptions {
  Vec Kp, Kd;                 // [1/s²], [1/s], (n,)
  double KF = 0.0, KI = 0.0;  // K_F [-], K_I [1/s]
  double Kv = 0.0;            // K_v on the force axes [1/s]
  Rule integral_rule = Rule::forward;  // ∫Δf (rule.hpp)
};

class Hybrid : public Controller {
 public:
  Hybrid(std::shared_ptr<Robot> robot, double dt, const HybridOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  // rules.py: ∫Δf and (trapezoid) its previous Δf, as the Python law's state_fields().
  Vec state() const override { return integral_.state(); }
  void set_state(const Vec& z) override { integral_.set_state(z); }
  Vec states() const override;  // ‖∫Δf‖

 private:
  HybridOptions o_;
  DiscreteIntegral integral_;
};

}  // namespace impedance_lab

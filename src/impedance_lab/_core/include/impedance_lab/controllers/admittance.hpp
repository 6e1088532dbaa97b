// controllers/admittance.py: x_r = x_d + x_a (the admittance, exact ZOH), IK, joint PD + g.
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"

namespace impedance_lab {

struct AdmittanceOptions {
  double inner_bandwidth = 0.0;  // ω of the inner joint PD [rad/s]
  RowMat zoh;                    // per axis (Φ₀₀, Φ₀₁, Φ₁₀, Φ₁₁, Γ₀, Γ₁), (n, 6)
  double ik_gain = 0.0;          // k_ik [1/s]
  Rule integral_rule = Rule::forward;  // the force held over each period (rule.hpp)
};

class Admittance : public Controller {
 public:
  Admittance(std::shared_ptr<Robot> robot, double dt, const AdmittanceOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  Vec state() const override;
  void set_state(const Vec& z) override;
  Vec states() const override;  // ‖x_a‖

 private:
  AdmittanceOptions o_;
  void advance(const Vec& u);  // z ← Φ z + Γ u, per axis
  Vec Kp_, Kv_, q_r_, x_a_, dx_a_, prev_error_;
  bool have_prev_ = false;
};

}  // namespace impedance_lab

// controllers/dac.py: the direct adaptive controller (eqs. 8–14).
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"
#include "impedance_lab/redundancy.hpp"

namespace impedance_lab {

struct DACOptions {
  Vec K1;                    // diag K₁ [N·s/m], (n,)
  double Lambda = 0.0;       // Λ [1/s]
  Vec alpha0, alpha1, beta;  // α_i0 [1/s], α_i1 [1/m], β_i, each (4,) for (f_a, A, B, K_a)
  Vec f_a0;                  // initial f_a [N], (n,) (empty: zero)
  Mat A0, B0, K_a0;          // initial A, B, K_a, (n, n) each (empty: zero)
  NullSpace null_space;      // the posture task of a redundant arm
  double damping = 0.0;      // λ of damped least squares [m]
  Rule adaptation_rule = Rule::forward;  // eqs. 11–14 (rule.hpp)
};

class DAC : public Controller {
 public:
  DAC(std::shared_ptr<Robot> robot, double dt, const DACOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  Vec state() const override;
  void set_state(const Vec& z) override;
  Vec states() const override;  // ‖f_a‖, ‖A‖_F, ‖B‖_F, ‖K_a‖_F

 private:
  DACOptions o_;
  Mat K1_;
  // α_i of this sample [1/s] (α_i0 + α_i1 ‖ẋ‖).
  void alphas(const Sample& s, double alpha[4]) const;
  bool alpha_constant_;
  double keep_[4], dt_beta_[4];
  Vec f_a_;
  Mat A_, B_, K_a_;
  // The previous sample's σ, ẋ_r, ẍ_r and α_i (trapezoid).
  Vec prev_sigma_, prev_dx_r_, prev_ddx_r_;
  double prev_alpha_[4];
  bool have_prev_ = false;
};

}  // namespace impedance_lab

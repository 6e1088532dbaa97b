// controllers/iac.py: the passivity-based adaptive controller (eqs. 15–23).
#pragma once

#include "impedance_lab/controller.hpp"
#include "impedance_lab/controllers/rule.hpp"
#include "impedance_lab/parameterization.hpp"
#include "impedance_lab/redundancy.hpp"

namespace impedance_lab {

enum class DampingSpace : int { task = 0, paper = 1, joint = 2 };

struct IACOptions {
  std::shared_ptr<Parameterization> parameterization;  // W and its parameter order
  Vec K_D;                   // diag K_D [N·s/m] (per joint [N·m·s/rad] for joint), (n,)
  Vec gamma_inv;             // Γ⁻¹ diagonal, (m,)
  Vec p0;                    // p̂(0), (m,)
  double lambda1 = 0.0;      // λ₁ [1/s]
  double lambda2 = 0.0;      // λ₂ [m/(N·s²)] = [1/kg]
  bool adapt = true;         // false freezes p̂
  DampingSpace kd_space = DampingSpace::task;
  double integral_scale = 1.0;       // multiplies λ₂ on ∫Δf in eq. 20 [-]
  double integral_leak = 0.0;        // leak of ∫Δf [1/s]
  double integral_hold_below = 0.0;  // hold ∫Δf while |S f| ≤ this [N]
  Rule integral_rule = Rule::forward;    // ∫Δf of eq. 20 (rule.hpp)
  Rule adaptation_rule = Rule::forward;  // p̂ of eq. 23 (rule.hpp)
  NullSpace null_space;
  double damping = 0.0;      // λ of damped least squares [m]
};

class IAC : public Controller {
 public:
  IAC(std::shared_ptr<Robot> robot, double dt, const IACOptions& options);
  void reset(const Sample& sample, const Target& target) override;
  Vec compute(const Sample& s, const Target& t) override;
  Vec state() const override;
  void set_state(const Vec& z) override;
  Vec states() const override;  // ‖p̂ − p̂(0)‖, ‖∫Δf‖, p̂

 private:
  // q̇_r, q̈_r and the null-space damping from ẋ_r, ẍ_r (J⁻¹, or J⁺ᴹ for redundant arms).
  void joint_reference(const Sample& s, const Vec& dx_r, const Vec& ddx_r, Vec& dq_r,
                       Vec& ddq_r, Vec& null_damping) const;
  bool held(const Sample& s, const Target& t) const;
  IACOptions o_;
  Mat K_D_;
  double lambda2_integral_;
  bool general_;
  DiscreteIntegral force_integral_;
  Vec p_hat_, prev_rate_;  // p̂; Γ⁻¹ Wᵀ (q̇_r − q̇) of the previous sample (trapezoid)
  bool have_prev_rate_ = false;
};

}  // namespace impedance_lab

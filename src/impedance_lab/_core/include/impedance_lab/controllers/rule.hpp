// controllers/rules.py: the discretization rule of a discrete integral or adaptation law.
//
// For d/dt I = u − leak·I sampled every T_s, the value the law uses at sample k:
//   forward    I_k = Σ_{j<k} T_s u_j                   (update after τ_k: explicit Euler)
//   backward   I_k = Σ_{j≤k} T_s u_j                   (update before τ_k; the leak implicit)
//   trapezoid  I_k = Σ_{j<k} T_s (u_j + u_{j+1})/2     (update before τ_k; the leak too)
// A held sample (IAC's conditional integration) freezes I; the trapezoid restarts after it.
#pragma once

#include "impedance_lab/state.hpp"
#include "impedance_lab/types.hpp"

namespace impedance_lab {

enum class Rule : int { forward = 0, backward = 1, trapezoid = 2 };

// ∫u dt by a Rule, with an optional leak [1/s]; before() runs before τ_k, after() after it.
class DiscreteIntegral {
 public:
  void configure(Rule rule, double dt, double leak = 0.0) {
    rule_ = rule;
    dt_ = dt;
    half_dt_ = 0.5 * dt;
    leak_ = leak;
    keep_ = 1.0 - dt * leak;                  // forward: (1 − T_s·leak)
    implicit_ = 1.0 / (1.0 + dt * leak);      // backward: 1/(1 + T_s·leak)
    half_keep_ = 1.0 - half_dt_ * leak;       // trapezoid: (1 − T_s·leak/2) ...
    half_implicit_ = 1.0 / (1.0 + half_dt_ * leak);  // ... / (1 + T_s·leak/2)
  }
  void reset(Eigen::Index n) {
    value_ = Vec::Zero(n);
    have_prev_ = false;
  }
  // Sample k's contribution, for the rules that include it in I_k.
  void before(const Vec& u, bool held = false) {
    if (rule_ == Rule::forward) return;
    if (held) {
      have_prev_ = false;
      return;
    }
    if (rule_ == Rule::backward) {
      if (leak_ == 0.0) value_ = value_ + dt_ * u;
      else value_ = implicit_ * (value_ + dt_ * u);
    } else {
      if (have_prev_) {
        if (leak_ == 0.0) value_ = value_ + half_dt_ * (prev_ + u);
        else value_ = half_implicit_ * (half_keep_ * value_ + half_dt_ * (prev_ + u));
      }
      prev_ = u;
      have_prev_ = true;
    }
  }
  // Sample k's contribution for the forward rule (I_{k+1}).
  void after(const Vec& u, bool held = false) {
    if (rule_ != Rule::forward || held) return;
    if (leak_ == 0.0) value_ = value_ + dt_ * u;
    else value_ = keep_ * value_ + dt_ * u;
  }
  const Vec& value() const { return value_; }
  // rules.py state_fields: I, then (trapezoid) the flag and the previous u.
  void write_state(StateOut& out) const {
    out.put(value_);
    if (rule_ == Rule::trapezoid) out.maybe(have_prev_, prev_, value_.size());
  }
  // The whole state of a law whose only memory is this integral (parallel, hybrid,
  // Seraji–Colbert; rules.py ForceIntegralState).
  Vec state() const {
    StateOut out;
    write_state(out);
    return out.vector();
  }
  void set_state(const Vec& z) {
    StateIn in(z);
    read_state(in);
    in.done();
  }
  void read_state(StateIn& in) {
    const Eigen::Index n = value_.size();
    value_ = in.vec(n);
    if (rule_ == Rule::trapezoid) {
      have_prev_ = in.flag();
      prev_ = in.vec(n);
    }
  }

 private:
  Rule rule_ = Rule::forward;
  double dt_ = 0.0, half_dt_ = 0.0, leak_ = 0.0, keep_ = 1.0, implicit_ = 1.0;
  double half_keep_ = 1.0, half_implicit_ = 1.0;
  bool have_prev_ = false;
  Vec value_, prev_;
};

}  // namespace impedance_lab

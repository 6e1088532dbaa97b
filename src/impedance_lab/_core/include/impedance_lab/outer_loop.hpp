// outer_loop.py HybridImpedance: the target trajectory of eqs. 4–7.
#pragma once

#include <memory>

#include "impedance_lab/robot.hpp"
#include "impedance_lab/signals.hpp"

namespace impedance_lab {

struct OuterLoopOptions {
  Vec M_d, B_d, K_d;  // desired inertia, damping, stiffness per task axis, (n,)
  RowMat selection;   // S, (n, n)
  bool turning = false;  // S turns with the surface normal (HybridImpedance.turn_with)
};

class OuterLoop {
 public:
  OuterLoop(std::shared_ptr<Robot> robot, double dt, const OuterLoopOptions& options);
  void reset(const Vec& x, const Vec& dx);
  // The target of this period for the sample and the desired motion and force; then
  // integrates x_t, ẋ_t over T_s (forward Euler, eq. 4).
  void step(const Sample& s, const Vec& x_d, const Vec& dx_d, const Vec& ddx_d, const Vec& f_d,
            Target& target);
  bool turning() const { return turning_; }
  // outer_loop.py state_fields: x_t, ẋ_t.
  Vec state() const;
  void set_state(const Vec& z);
  // S ← d dᵀ, d = −n on the translational rows, normalized (0 if n has no component there);
  // returns d, (n,) (HybridImpedance.turn).
  const Vec& turn(const Vec3& normal);

 private:
  std::shared_ptr<Robot> robot_;
  double dt_;
  Vec M_inv_, B_d_, K_d_;
  Mat S_, I_minus_S_;
  Vec x_t_, dx_t_;
  bool turning_ = false;
  Vec d_;
};

}  // namespace impedance_lab

// controllers/impedance.py: τ = g + Jᵀ(K e + D ė [+ f_d]) [+ C q̇].
#pragma once

#include "impedance_lab/controller.hpp"

namespace impedance_lab {

struct ImpedanceOptions {
  Vec K, D;                      // [N/m | N·m/rad], [N·s/m | N·m·s/rad], (n,)
  bool coriolis = true;          // add C q̇
  bool force_feedforward = true;  // add f_d
};

class Impedance : public Controller {
 public:
  Impedance(std::shared_ptr<Robot> robot, double dt, const ImpedanceOptions& options);
  Vec compute(const Sample& s, const Target& t) override;

 private:
  ImpedanceOptions o_;
};

}  // namespace impedance_lab

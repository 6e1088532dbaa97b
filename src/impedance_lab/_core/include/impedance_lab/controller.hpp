// The inner-loop controller concept (controllers/controller.py): τ from a sample and a target.
// One subclass per law under controllers/, each with its options struct; a Python subclass
// (the trampoline of bindings/controllers.cpp) runs inside the compiled loop too.
#pragma once

#include <memory>

#include "impedance_lab/robot.hpp"
#include "impedance_lab/signals.hpp"
#include "impedance_lab/state.hpp"

namespace impedance_lab {

class Controller {
 public:
  Controller(std::shared_ptr<Robot> robot, double dt) : robot_(std::move(robot)), dt_(dt) {}
  virtual ~Controller() = default;
  // Prepare for a run starting at this sample (stateless laws need nothing).
  virtual void reset(const Sample& sample, const Target& target) {}
  // Joint torque τ [N·m], (nv,), to hold over the next period.
  virtual Vec compute(const Sample& sample, const Target& target) = 0;
  // The logged state values, in the order of the Python law's state_norms().
  virtual Vec states() const { return Vec(); }
  // The law's memory between periods, in the layout of its Python twin's state_fields()
  // (state.hpp); none by default.
  virtual Vec state() const { return Vec(); }
  virtual void set_state(const Vec& z) { StateIn(z).done(); }
  // True for a Python subclass: the loop then keeps the interpreter lock.
  virtual bool needs_gil() const { return false; }

  const std::shared_ptr<Robot>& robot() const { return robot_; }
  double dt() const { return dt_; }

 protected:
  std::shared_ptr<Robot> robot_;
  double dt_;
};

}  // namespace impedance_lab

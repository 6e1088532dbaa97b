// The compiled closed loop (simulation/simulator.py simulate, the readable specification):
// it composes a plant, a sensor chain, the outer loop, a controller and an actuator chain,
// and never asks what kind any of them is.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "impedance_lab/actuator_stage.hpp"
#include "impedance_lab/controller.hpp"
#include "impedance_lab/outer_loop.hpp"
#include "impedance_lab/plant.hpp"
#include "impedance_lab/sensor_stage.hpp"
#include "impedance_lab/stop.hpp"

namespace impedance_lab {

// x_d(t), f_d(t) tabulated at the samples (any profile plug-in, a user's included).
struct Tables {
  RowMat x_d, dx_d, ddx_d;  // desired motion and its rates, (N + 1, n)
  Vec f_d;                  // desired normal force [N], (N + 1,)
  Vec push_direction;       // d, direction of f_e in task coordinates, (n,)
};

// simulation/experiment.py DivergenceLimits, with the plant's joint ranges.
struct Limits {
  double max_joint_speed = 50.0, max_torque = 1e5, min_singular_value = 1e-3;
  bool check_joint_limits = false;
  Vec lower, upper;  // ranges of the coordinates of q [rad | m], (nq,)
  IVec limited;      // 1 where a coordinate has a range that binds (never a continuous joint's), (nq,)
};

struct Loop {
  int steps = 0;    // N control periods (N + 1 samples)
  double dt = 0.0;  // T_s [s]
  Vec q0, dq0;      // initial state [rad], [rad/s]
  std::shared_ptr<Plant> plant;
  std::shared_ptr<Robot> robot;  // the controller's model (task kinematics)
  std::vector<std::shared_ptr<SensorStage>> sensor;
  std::shared_ptr<OuterLoop> outer;
  std::shared_ptr<Controller> controller;
  std::vector<std::shared_ptr<ActuatorStage>> actuator;
  Tables tables;
  Limits limits;
};

// One row per sample k = 0 … last; how the run ended in `stop`.
struct Log {
  RowMat q, dq, tau, tau_applied;             // (N + 1, nv); tau_applied 0 rows when ideal
  RowMat x, dx, x_t, dx_t, f_measured;        // (N + 1, n)
  Vec f_e, f_friction;                        // [N], (N + 1,); f_friction 0 when none
  RowMat push;                                // d_k when S turns (curved surface), (N + 1, n); else 0 rows
  RowMat states;                              // the controller's states, (N + 1, n_states)
  Vec controller_seconds;                     // wall time of each controller call [s]
  int last = 0;                               // index of the last sample kept
  Stop stop;
  double loop_seconds = 0.0;                  // wall time of the loop alone [s]
};

// One period of the loop at a time, from any state (simulation/period_map.py): the state z is
// the plant's (q, q̇), then the controller's, the outer loop's, each sensor stage's and each
// actuator stage's state(), in that order. Holds a copy of the loop (its parts shared).
class Stepper {
 public:
  // bounded: the loop's own divergence bounds stop a period; else none does.
  Stepper(const Loop& loop, bool bounded);
  ~Stepper();
  Eigen::Index size() const;
  // The size of each part's state: plant, controller, outer loop, sensors…, actuators….
  std::vector<Eigen::Index> sizes() const;
  Vec state() const;
  void set_state(const Vec& z);
  // Period k from the current state (measure, control, advance, as simulate's period k
  // without its log row); false when it stopped (a non-finite torque leaves q, q̇ NaN).
  bool period(int k);
  // set_state(z), period(k), state().
  Vec step(int k, const Vec& z);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs the loop; `interrupted` is asked every 1000 periods whether to stop.
Log simulate(Loop& loop, const std::function<bool()>& interrupted);

}  // namespace impedance_lab

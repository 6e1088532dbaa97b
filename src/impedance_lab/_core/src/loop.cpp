// The compiled closed loop (loop.hpp): simulation/simulator.py simulate, step for step.
#include "impedance_lab/loop.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace impedance_lab {

namespace {

using clock = std::chrono::steady_clock;

// simulator.py _may_be_singular: the cheap bound σ_min ≥ |det J| / ‖J‖_F^(n−1).
bool may_be_singular(const Mat& J, double bound) {
  const auto n = J.rows();
  if (n != J.cols()) return true;
  const double det = n == 2 ? std::abs(J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0))
                            : std::abs(J.determinant());
  const double fro = std::sqrt(J.cwiseProduct(J).sum());
  return det < bound * std::pow(fro, static_cast<double>(n - 1));
}

void check(const Loop& L) {
  require(L.plant && L.robot && L.outer && L.controller, "the loop lacks a part");
  const int nv = L.robot->nv(), nq = L.robot->nq(), n = L.robot->n();
  const Eigen::Index N = L.steps;
  require(L.plant->robot().nv() == nv, "plant and controller robots have different joints");
  require(N >= 0 && L.dt > 0.0, "steps or dt out of range");
  require(L.q0.size() == L.robot->nq() && L.dq0.size() == nv, "q0 or dq0 has the wrong size");
  const Tables& T = L.tables;
  require(T.x_d.rows() == N + 1 && T.x_d.cols() == n && T.dx_d.rows() == N + 1 &&
              T.dx_d.cols() == n && T.ddx_d.rows() == N + 1 && T.ddx_d.cols() == n,
          "x_d, dx_d and ddx_d must be (N + 1, n)");
  require(T.f_d.size() == N + 1 && T.push_direction.size() == n, "f_d or push_direction size");
  for (const auto& stage : L.sensor) {
    require(stage && (stage->table_length() == 0 || stage->table_length() >= N + 1),
            "a sensor stage's table is shorter than the run");
  }
  for (const auto& stage : L.actuator) require(stage != nullptr, "a missing actuator stage");
  const Limits& lim = L.limits;
  require(!lim.check_joint_limits ||
              (lim.lower.size() == nq && lim.upper.size() == nq && lim.limited.size() == nq),
          "joint limits need one entry per coordinate of q");
}

// The state of one run: the loop's parts, its log and the signals of the current period.
struct Run {
  Loop& L;
  Log log;
  int N, nv, n;
  Vec q, dq, tau, tau_applied;
  Sample sample;
  Target target;
  ContactForce contact;
  bool logs_friction;
  bool full_view;  // a Python controller sees the tool frame too (TaskKinematics)

  explicit Run(Loop& loop)
      : L(loop), N(loop.steps), nv(loop.robot->nv()), n(loop.robot->n()), q(loop.q0),
        dq(loop.dq0) {
    const Eigen::Index rows = N + 1;
    log.q.resize(rows, loop.robot->nq());  // Pinocchio's configuration (cos, sin: continuous)
    for (RowMat* a : {&log.dq, &log.tau}) a->resize(rows, nv);
    for (RowMat* a : {&log.x, &log.dx, &log.x_t, &log.dx_t, &log.f_measured}) a->resize(rows, n);
    log.tau_applied.resize(L.actuator.empty() ? 0 : rows, nv);
    log.f_e.resize(rows);
    const ContactLaw* contact_law = L.plant->contact();
    logs_friction = contact_law != nullptr && contact_law->logs_friction();
    log.f_friction.resize(logs_friction ? rows : 0);
    log.push.resize(L.outer->turning() ? rows : 0, n);
    log.controller_seconds.resize(rows);
    log.last = N;
    full_view = L.controller->needs_gil();
    sample.x.resize(n);
    sample.force.resize(n);
    sample.J.resize(n, nv);
    sample.dJ.resize(n, nv);
    for (auto& stage : L.sensor) stage->reset();
    for (auto& stage : L.actuator) stage->reset();
  }

  void stop(StopKind kind, int k, double t, int last, int joint = -1, double value = 0.0,
            bool with_q = false) {
    log.stop.kind = kind;
    log.stop.t = t;
    log.stop.joint = joint;
    log.stop.value = value;
    if (with_q) log.stop.q = q;
    log.last = last;
  }

  // 1. sample: the contact force, the sensor's reading, the task kinematics; false when J is
  // near-singular (the run stops before this sample is logged).
  bool measure(int k) {
    contact = L.plant->sample(k, q, dq);
    if (logs_friction) log.f_friction[k] = contact.friction.norm();
    Vec3 f = -contact.on_robot;  // on the environment [N]
    for (auto& stage : L.sensor) f = stage->measure(k, f);
    sample.force.setZero();
    for (int i = 0; i < L.robot->nl(); ++i) sample.force[i] = f[L.robot->lin_rows()[i]];
    sample.t = k * L.dt;
    L.robot->kinematics(q, dq, sample.x, sample.J, sample.dJ);
    if (full_view) L.robot->tool_frame(sample.tool_position, sample.tool_rotation, sample.J6);
    const double bound = L.limits.min_singular_value;
    if (bound > 0.0 && may_be_singular(sample.J, bound)) {
      const double sigma_min = Eigen::JacobiSVD<Mat>(sample.J).singularValues().minCoeff();
      if (sigma_min < bound) {
        stop(StopKind::singular, k, sample.t, k - 1, -1, sigma_min, true);
        return false;
      }
    }
    sample.q = q;
    sample.dq = dq;
    sample.dx = sample.J * dq;
    return true;
  }

  // 2–3. the outer loop's target and the controller's τ, then the actuators.
  void control(int k) {
    const Tables& T = L.tables;
    if (k == 0) L.outer->reset(sample.x, sample.dx);
    if (L.outer->turning()) {  // a curved surface: S and the push from the local normal
      const ContactLaw* law = L.plant->contact();
      require(law != nullptr, "a turning selection needs a contact law");
      const Vec& d = L.outer->turn(law->normal_at(L.plant->tool_position()));
      log.push.row(k) = d.transpose();
      L.outer->step(sample, T.x_d.row(k).transpose(), T.dx_d.row(k).transpose(),
                    T.ddx_d.row(k).transpose(), T.f_d[k] * d, target);
    } else {
      L.outer->step(sample, T.x_d.row(k).transpose(), T.dx_d.row(k).transpose(),
                    T.ddx_d.row(k).transpose(), T.f_d[k] * T.push_direction, target);
    }
    if (k == 0) L.controller->reset(sample, target);
    const auto c0 = clock::now();
    tau = L.controller->compute(sample, target);
    log.controller_seconds[k] = std::chrono::duration<double>(clock::now() - c0).count();
    require(tau.size() == nv, "the controller's torque has the wrong size");
    tau_applied = tau;
    for (auto& stage : L.actuator) tau_applied = stage->apply(tau_applied);
  }

  void record(int k) {
    log.q.row(k) = q.transpose();
    log.dq.row(k) = dq.transpose();
    log.tau.row(k) = tau.transpose();
    if (log.tau_applied.rows() > 0) log.tau_applied.row(k) = tau_applied.transpose();
    log.x.row(k) = sample.x.transpose();
    log.dx.row(k) = sample.dx.transpose();
    log.x_t.row(k) = target.x.transpose();
    log.dx_t.row(k) = target.dx.transpose();
    log.f_measured.row(k) = sample.force.transpose();
    log.f_e[k] = contact.normal;
    const Vec states = L.controller->states();
    if (k == 0) log.states.resize(N + 1, states.size());
    require(states.size() == log.states.cols(), "the controller's state count changed");
    log.states.row(k) = states.transpose();
  }

  // Stop at period k when `values` are not finite or one exceeds `bound` (the largest one);
  // "not (x <= bound)" catches NaN too, as in the Python engine.
  bool exceeds(int k, double t, bool finite, const Vec& values, double bound, StopKind nan_kind,
               StopKind bound_kind) {
    if (finite && values.cwiseAbs().maxCoeff() <= bound) return false;
    if (!finite) {
      stop(nan_kind, k, t, k);
      return true;
    }
    Eigen::Index j;
    values.cwiseAbs().maxCoeff(&j);
    stop(bound_kind, k, t, k, static_cast<int>(j), values[j]);
    return true;
  }

  // 4. the plant over T_s and the divergence checks; false when the run stops.
  bool advance(int k) {
    const double t = k * L.dt;  // the stop record holds the period's start t_k
    const Limits& lim = L.limits;
    if (exceeds(k, t, tau.allFinite(), tau, lim.max_torque, StopKind::torque_nonfinite,
                StopKind::torque_bound)) {
      return false;
    }
    L.plant->step(k, L.dt, q, dq, tau_applied);
    const bool finite = q.allFinite() && dq.allFinite();
    if (exceeds(k, t, finite, dq, lim.max_joint_speed, StopKind::state_nonfinite,
                StopKind::speed_bound)) {
      return false;
    }
    if (!lim.check_joint_limits) return true;
    // Over the coordinates of q (a continuous joint's cos, sin are never limited); the stop
    // names the coordinate, which compiled.py maps to its joint.
    for (int j = 0; j < static_cast<int>(q.size()); ++j) {
      if (lim.limited[j] && (q[j] < lim.lower[j] - 1e-9 || q[j] > lim.upper[j] + 1e-9)) {
        stop(StopKind::joint_limit, k, t, k, j, q[j], true);
        return false;
      }
    }
    return true;
  }
};

}  // namespace

struct Stepper::Impl {
  Loop L;
  Run run;
  Impl(const Loop& loop, bool bounded) : L(with_bounds(loop, bounded)), run(L) {}
  static Loop with_bounds(const Loop& loop, bool bounded) {
    check(loop);
    Loop L = loop;
    if (!bounded) {
      L.limits.max_joint_speed = L.limits.max_torque = std::numeric_limits<double>::infinity();
      L.limits.min_singular_value = 0.0;
      L.limits.check_joint_limits = false;
    }
    return L;
  }
};

Stepper::Stepper(const Loop& loop, bool bounded) : impl_(std::make_unique<Impl>(loop, bounded)) {}
Stepper::~Stepper() = default;

std::vector<Eigen::Index> Stepper::sizes() const {
  const Loop& L = impl_->L;
  std::vector<Eigen::Index> out{impl_->run.q.size() + impl_->run.dq.size(),
                                L.controller->state().size(), L.outer->state().size()};
  for (const auto& s : L.sensor) out.push_back(s->state().size());
  for (const auto& a : L.actuator) out.push_back(a->state(impl_->run.nv).size());
  return out;
}

Eigen::Index Stepper::size() const {
  Eigen::Index n = 0;
  for (Eigen::Index s : sizes()) n += s;
  return n;
}

Vec Stepper::state() const {
  const Loop& L = impl_->L;
  const Run& run = impl_->run;
  std::vector<Vec> parts{run.q, run.dq, L.controller->state(), L.outer->state()};
  for (const auto& s : L.sensor) parts.push_back(s->state());
  for (const auto& a : L.actuator) parts.push_back(a->state(run.nv));
  Eigen::Index n = 0;
  for (const Vec& p : parts) n += p.size();
  Vec z(n);
  Eigen::Index i = 0;
  for (const Vec& p : parts) {
    z.segment(i, p.size()) = p;
    i += p.size();
  }
  return z;
}

void Stepper::set_state(const Vec& z) {
  const std::vector<Eigen::Index> n = sizes();
  Eigen::Index total = 0;
  for (Eigen::Index s : n) total += s;
  require(z.size() == total, "the state vector has the wrong size for this loop");
  Loop& L = impl_->L;
  Run& run = impl_->run;
  const Eigen::Index nq = run.q.size(), nv = run.dq.size();
  run.q = z.segment(0, nq);
  run.dq = z.segment(nq, nv);
  Eigen::Index i = n[0];
  auto next = [&](Eigen::Index size) {
    Vec part = z.segment(i, size);
    i += size;
    return part;
  };
  L.controller->set_state(next(n[1]));
  L.outer->set_state(next(n[2]));
  size_t p = 3;
  for (auto& s : L.sensor) s->set_state(next(n[p++]));
  for (auto& a : L.actuator) a->set_state(next(n[p++]), run.nv);
}

bool Stepper::period(int k) {
  Run& run = impl_->run;
  require(k >= 0 && k < run.N, "the period is outside the run");
  run.log.stop = Stop();
  if (!run.measure(k)) return false;
  run.control(k);
  if (run.advance(k)) return true;
  if (!run.tau.allFinite()) {  // no next state
    run.q.setConstant(std::numeric_limits<double>::quiet_NaN());
    run.dq.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return false;
}

Vec Stepper::step(int k, const Vec& z) {
  set_state(z);
  period(k);
  return state();
}

Log simulate(Loop& loop, const std::function<bool()>& interrupted) {
  check(loop);
  Run run(loop);
  const auto start = clock::now();
  for (int k = 0; k <= run.N; ++k) {
    if (k % 1000 == 999 && interrupted && interrupted()) {
      run.stop(StopKind::interrupted, k, k * loop.dt, k - 1);
      break;
    }
    if (!run.measure(k)) break;
    run.control(k);
    run.record(k);
    if (k == run.N || !run.advance(k)) break;
  }
  if (run.log.states.rows() == 0) run.log.states.resize(0, 0);
  run.log.loop_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return std::move(run.log);
}

}  // namespace impedance_lab

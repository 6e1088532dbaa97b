// The compiled closed loop: see engine.hpp. Each block below names the Python it mirrors; the
// Python engine is the specification, and tests/test_compiled.py holds the two together to 1e-9.
#include "engine.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "model.hpp"

namespace impedance_lab {
namespace {

using namespace detail;

// simulator.py _may_be_singular: the cheap bound σ_min ≥ |det J| / ‖J‖_F^(n−1).
bool may_be_singular(const Mat& J, double bound) {
  const auto n = J.rows();
  if (n != J.cols()) return true;
  const double det = n == 2 ? std::abs(J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0))
                            : std::abs(J.determinant());
  const double fro = std::sqrt(J.cwiseProduct(J).sum());
  return det < bound * std::pow(fro, static_cast<double>(n - 1));
}

double frobenius(const Mat& A) { return std::sqrt(A.cwiseProduct(A).sum()); }

// environment/delay_line.py DelayLine: d samples of delay, primed with the first value.
struct DelayLine {
  int samples = 0;
  std::deque<Vec> line;
  Vec push(const Vec& value) {
    if (line.empty()) line.assign(static_cast<size_t>(samples), value);
    line.push_back(value);
    Vec out = line.front();
    line.pop_front();
    return out;
  }
};

// environment/sensors: the stages of the sensor chain, each with its state (SensorChain).
struct SensorChain {
  const Settings& s;
  std::vector<int> row;  // the stage's table: its Gaussian or dropout index
  std::vector<Vec> y, u, last;
  std::vector<bool> started;
  std::vector<DelayLine> delays;

  explicit SensorChain(const Settings& settings) : s(settings) {
    const auto S = s.sensor_kinds.size();
    int gaussian = 0, dropout = 0;
    for (Eigen::Index i = 0; i < S; ++i) {
      const int kind = s.sensor_kinds[i];
      row.push_back(kind == kGaussian ? gaussian++ : kind == kDropout ? dropout++ : -1);
      DelayLine line;
      line.samples = kind == kDelay ? static_cast<int>(s.sensor_params(i, 0)) : 0;
      delays.push_back(line);
    }
    y.assign(S, Vec());
    u.assign(S, Vec());
    last.assign(S, Vec());
    started.assign(S, false);
  }

  Vec measure(int k, Vec f) {  // the reading at sample k of the true force f [N], (3,)
    const Eigen::Index samples = s.steps + 1;
    for (size_t i = 0; i < row.size(); ++i) {
      const auto p = s.sensor_params.row(static_cast<Eigen::Index>(i));
      switch (s.sensor_kinds[static_cast<Eigen::Index>(i)]) {
        case kGaussian:  // gaussian.py: f + N(0, σ²), σ = 0 reads exactly
          if (p[0] != 0.0) f = f + s.sensor_noise.row(row[i] * samples + k).transpose();
          break;
        case kBias:  // bias.py
          f = f + p.transpose();
          break;
        case kLowPass:  // lowpass.py: y ← a y + (1 − a) u, settled on the first input
          if (!started[i]) {
            y[i] = f;
            u[i] = f;
            started[i] = true;
          } else {
            y[i] = p[0] * y[i] + (1.0 - p[0]) * u[i];
            u[i] = f;
          }
          f = y[i];
          break;
        case kDelay:  // delay.py
          f = delays[i].push(f);
          break;
        case kDropout: {  // dropout.py: a lost reading repeats the last one
          const bool lost = s.sensor_uniform(row[i], k) < p[0];
          if (!started[i] || !lost) {
            last[i] = f;
            started[i] = true;
          }
          f = last[i];
          break;
        }
        case kQuantization:  // quantization.py: q round(f / q), half to even like numpy
          for (Eigen::Index j = 0; j < f.size(); ++j) f[j] = p[0] * std::nearbyint(f[j] / p[0]);
          break;
        default:  // saturation.py
          f = f.cwiseMax(-p[0]).cwiseMin(p[0]);
          break;
      }
    }
    return f;
  }
};

// actuators/: the stages between the controller's τ and the plant (ActuatorChain).
struct ActuatorChain {
  const Settings& s;
  std::vector<Vec> last;
  std::vector<bool> started;
  std::vector<DelayLine> delays;

  explicit ActuatorChain(const Settings& settings) : s(settings) {
    const auto A = s.actuator_kinds.size();
    for (Eigen::Index i = 0; i < A; ++i) {
      DelayLine line;
      line.samples =
          s.actuator_kinds[i] == kCommandDelay ? static_cast<int>(s.actuator_params(i, 0)) : 0;
      delays.push_back(line);
    }
    last.assign(A, Vec());
    started.assign(A, false);
  }

  bool empty() const { return s.actuator_kinds.size() == 0; }

  Vec apply(Vec tau) {  // the torque applied for the commanded τ [N·m], (nv,)
    for (size_t i = 0; i < delays.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const Vec p = s.actuator_params.row(ii).transpose();
      switch (s.actuator_kinds[ii]) {
        case kTorqueSaturation:  // saturation.py
          tau = tau.cwiseMax(-p).cwiseMin(p);
          break;
        case kRateLimit:  // rate_limit.py: |Δτ| ≤ ρ T_s per period
          if (!started[i]) {
            last[i] = tau;
            started[i] = true;
          } else {
            const Vec step = p * s.dt;
            last[i] = last[i] + (tau - last[i]).cwiseMax(-step).cwiseMin(step);
          }
          tau = last[i];
          break;
        default:  // delay.py
          tau = delays[i].push(tau);
          break;
      }
    }
    return tau;
  }
};

// robot/redundancy.py Projection: a generalized inverse of J, its null-space projector, and
// their time derivatives.
struct Projection {
  Mat inverse, null, inverse_dot, null_dot;
};

// redundancy.py dynamically_consistent: J⁺ᴹ = M⁻¹Jᵀ(J M⁻¹ Jᵀ + λ² I)⁻¹, N = I − J⁺ᴹ J, and with
// J̇ and Ṁ = C + Cᵀ their derivatives (d(M⁻¹)/dt = −M⁻¹ Ṁ M⁻¹, Λ̇ = −Λ Ȧ Λ).
Projection dynamically_consistent(const Mat& J, const Mat& M, const Mat* J_dot, const Mat* M_dot,
                                  double damping) {
  const auto n = J.rows(), nv = J.cols();
  const Mat Minv = M.inverse();
  const Mat A = J * Minv * J.transpose() + damping * damping * Mat::Identity(n, n);
  const Mat Lam = A.inverse();  // Λ
  Projection P;
  P.inverse = Minv * J.transpose() * Lam;
  P.null = Mat::Identity(nv, nv) - P.inverse * J;
  if (J_dot == nullptr || M_dot == nullptr) return P;
  const Mat dMinv = -Minv * *M_dot * Minv;
  const Mat dA = *J_dot * Minv * J.transpose() + J * dMinv * J.transpose() +
                 J * Minv * J_dot->transpose();
  const Mat dLam = -Lam * dA * Lam;
  P.inverse_dot = dMinv * J.transpose() * Lam + Minv * J_dot->transpose() * Lam +
                  Minv * J.transpose() * dLam;
  P.null_dot = -(P.inverse_dot * J + P.inverse * *J_dot);
  return P;
}

// redundancy.py moore_penrose: N = I − J⁺ J with J⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹.
Mat moore_penrose_null(const Mat& J, double damping) {
  const auto n = J.rows(), nv = J.cols();
  const Mat Jp = J.transpose() *
                 Mat(J * J.transpose() + damping * damping * Mat::Identity(n, n)).inverse();
  return Mat::Identity(nv, nv) - Jp * J;
}

// ------------------------------------------------------------------------------ checks
// compiled.py validates everything first; this second guard turns a wrong size that slipped
// through (or a direct call of the private module) into a ValueError, never a crash.
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("impedance_lab._engine: " + what);
}

void require_shape(const RowMat& a, Eigen::Index rows, Eigen::Index cols, const std::string& what) {
  require(a.rows() == rows && a.cols() == cols,
          what + " has shape (" + std::to_string(a.rows()) + ", " + std::to_string(a.cols()) +
              "), expected (" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
}

void require_size(Eigen::Index size, Eigen::Index expected, const std::string& what) {
  require(size == expected, what + " has " + std::to_string(size) + " entries, expected " +
                                std::to_string(expected));
}

int validate(const RobotSpec& r, const std::string& who) {
  const auto nj = r.parents.size();
  require(nj >= 1, who + ": no joints");
  require_size(r.kinds.size(), nj, who + ".kinds");
  require_shape(r.axes, nj, 3, who + ".axes");
  require_shape(r.rotations, 3 * nj, 3, who + ".rotations");
  require_shape(r.translations, nj, 3, who + ".translations");
  require_size(r.masses.size(), nj, who + ".masses");
  require_shape(r.levers, nj, 3, who + ".levers");
  require_shape(r.inertias, 3 * nj, 3, who + ".inertias");
  require_size(r.armature.size(), nj, who + ".armature");
  require_size(r.gravity.size(), 3, who + ".gravity");
  require_shape(r.tool_rotation, 3, 3, who + ".tool_rotation");
  require_size(r.tool_translation.size(), 3, who + ".tool_translation");
  require_shape(r.rotation_reference, 3, 3, who + ".rotation_reference");
  require(r.tool_joint >= 0 && r.tool_joint <= nj, who + ".tool_joint out of range");
  for (Eigen::Index j = 0; j < nj; ++j) {
    require(r.parents[j] >= 0 && r.parents[j] <= j, who + ".parents must precede their child");
    require(r.kinds[j] >= kRX && r.kinds[j] <= kPrismaticUnaligned, who + ".kinds out of range");
    require(r.masses[j] > 0.0, who + ": every body needs a positive mass");
  }
  require(r.lin_rows.size() + r.ang_rows.size() >= 1, who + ": an empty task");
  for (const IVec* rows : {&r.lin_rows, &r.ang_rows}) {
    for (Eigen::Index i = 0; i < rows->size(); ++i) {
      require((*rows)[i] >= 0 && (*rows)[i] <= 2, who + ": task rows must be 0, 1 or 2");
    }
  }
  return static_cast<int>(nj);
}

void validate(const RobotSpec& plant, const RobotSpec& model, const Settings& s) {
  const int nv = validate(plant, "plant");
  require(validate(model, "model") == nv, "plant and model have different joint counts");
  const Eigen::Index n = model.lin_rows.size() + model.ang_rows.size();
  const Eigen::Index N = s.steps;
  require(N >= 0 && s.dt > 0.0 && s.substeps >= 1, "steps, dt or substeps out of range");
  require_size(s.q0.size(), nv, "q0");
  require_size(s.dq0.size(), nv, "dq0");
  require_size(s.stiffness_sample.size(), N + 1, "stiffness_sample");
  require_shape(s.stiffness_stage, N * s.substeps, 3, "stiffness_stage");
  if (s.has_wall) require_size(s.normal.size(), 3, "normal");
  const auto S = s.sensor_kinds.size();
  require_shape(s.sensor_params, S, 3, "sensor_params");
  Eigen::Index gaussian = 0, dropout = 0;
  for (Eigen::Index i = 0; i < S; ++i) {
    const int kind = s.sensor_kinds[i];
    require(kind >= kGaussian && kind <= kSaturation, "sensor_kinds out of range");
    gaussian += kind == kGaussian;
    dropout += kind == kDropout;
    if (kind == kDelay) require(s.sensor_params(i, 0) >= 0.0, "a sensor delay must be >= 0");
    if (kind == kQuantization) require(s.sensor_params(i, 0) > 0.0, "quantization step <= 0");
  }
  require_shape(s.sensor_noise, gaussian * (N + 1), 3, "sensor_noise");
  require_shape(s.sensor_uniform, dropout, N + 1, "sensor_uniform");
  const auto A = s.actuator_kinds.size();
  require_shape(s.actuator_params, A, nv, "actuator_params");
  for (Eigen::Index i = 0; i < A; ++i) {
    const int kind = s.actuator_kinds[i];
    require(kind >= kTorqueSaturation && kind <= kCommandDelay, "actuator_kinds out of range");
    if (kind == kCommandDelay) require(s.actuator_params(i, 0) >= 0.0, "a delay must be >= 0");
  }
  if (s.has_joint_friction) {
    require_size(s.friction_viscous.size(), nv, "friction_viscous");
    require_size(s.friction_coulomb.size(), nv, "friction_coulomb");
  }
  require_shape(s.x_d, N + 1, n, "x_d");
  require_shape(s.dx_d, N + 1, n, "dx_d");
  require_shape(s.ddx_d, N + 1, n, "ddx_d");
  require_size(s.f_d.size(), N + 1, "f_d");
  require_size(s.push_direction.size(), n, "push_direction");
  require_size(s.M_d.size(), n, "M_d");
  require_size(s.B_d.size(), n, "B_d");
  require_size(s.K_d.size(), n, "K_d");
  require_shape(s.selection, n, n, "selection");
  require(s.controller >= 0 && s.controller <= 7, "controller must be 0 … 7");
  const bool general = s.has_null_space || s.singularity_damping != 0.0;
  if (s.controller != 0 && !general) {
    require(n == nv, "iac and baseline need a square task Jacobian without a null-space task");
  }
  if (s.has_null_space) {
    require_size(s.posture.size(), nv, "posture");
    require_size(s.null_stiffness.size(), nv, "null_stiffness");
    require_size(s.null_damping.size(), nv, "null_damping");
    require((s.null_damping.array() > 0.0).all(), "null_damping must be positive");
  }
  if (s.has_wall && !s.wall_plain) {
    require_size(s.point.size(), 3, "point");
    const auto F = s.feature_start.size();
    require_shape(s.feature_along, F, 3, "feature_along");
    require_size(s.feature_end.size(), F, "feature_end");
    require_size(s.feature_depth.size(), F, "feature_depth");
    if (s.retreat_sample.rows() > 0 || s.retreat_stage.rows() > 0) {
      require_shape(s.retreat_sample, N + 1, 2, "retreat_sample");
      require_shape(s.retreat_stage, N * s.substeps, 6, "retreat_stage");
    }
  }
  if (s.controller == 0) {
    require_size(s.K1.size(), n, "K1");
    require_size(s.alpha0.size(), 4, "alpha0");
    require_size(s.alpha1.size(), 4, "alpha1");
    require_size(s.beta.size(), 4, "beta");
  } else if (s.controller == 1) {
    const auto m = s.p0.size();
    require_size(s.gamma_inv.size(), m, "gamma_inv");
    require_size(s.K_D.size(), n, "K_D");
    require(s.kd_space >= 0 && s.kd_space <= 2, "kd_space must be 0, 1 or 2");
    if (s.regressor == 0) {
      require(s.map_inertial.rows() == 10 * nv && s.map_gravity.rows() == 10 * nv &&
                  s.map_inertial.cols() + s.map_gravity.cols() == m,
              "map_inertial and map_gravity must be (10 nb, m_i) and (10 nb, m_g), m_i + m_g = m");
    } else {
      require_size(s.columns.size(), m, "columns");
      for (Eigen::Index c = 0; c < m; ++c) {
        require(s.columns[c] >= 0 && s.columns[c] < 10 * nv, "columns out of range");
      }
    }
  } else if (s.controller == 2) {
    require_size(s.Kp.size(), n, "Kp");
    require_size(s.Kv.size(), n, "Kv");
  } else {
    require(n == nv, "the classic controllers need a square task Jacobian");
    if (s.controller == 3 || s.controller == 7) {
      require_size(s.K_task.size(), n, "K_task");
      require_size(s.D_task.size(), n, "D_task");
    } else if (s.controller == 4) {
      require_size(s.Kp_joint.size(), nv, "Kp_joint");
      require_size(s.Kv_joint.size(), nv, "Kv_joint");
      require_shape(s.admittance_zoh, n, 6, "admittance_zoh");
    } else {
      require_size(s.Kp.size(), n, "Kp");
      require_size(s.Kd.size(), n, "Kd");
    }
  }
  if (s.check_limits) {
    require_size(s.lower.size(), nv, "lower");
    require_size(s.upper.size(), nv, "upper");
    require_size(s.limited.size(), nv, "limited");
  }
}

}  // namespace

// ------------------------------------------------------------------------------ the loop
Log simulate(const RobotSpec& plant_spec, const RobotSpec& model_spec, const Settings& s,
             const std::function<bool()>& interrupted) {
  validate(plant_spec, model_spec, s);
  using clock = std::chrono::steady_clock;
  const auto loop_start = clock::now();
  Plant plant(plant_spec, s);
  Robot robot(model_spec);
  const int N = s.steps, nv = robot.nv, n = robot.n, nl = robot.nl;
  const double dt = s.dt;

  // Controller state and constants (controllers/dac.py, iac.py, baseline.py).
  const bool dac = s.controller == 0, iac = s.controller == 1;
  Vec zoo_integral = Vec::Zero(n);          // ∫Δf of parallel, hybrid, seraji_colbert [N·s]
  Vec x_a = Vec::Zero(n), dx_a = Vec::Zero(n);  // admittance offset [m | rad], [m/s | rad/s]
  Vec q_r = s.q0;                           // admittance joint reference [rad]
  Vec f_a = Vec::Zero(n);
  Mat A = Mat::Zero(n, n), B = Mat::Zero(n, n), K_a = Mat::Zero(n, n);
  const Mat K1 = s.K1.asDiagonal();
  const bool alpha_constant = dac && (s.alpha1.array() == 0.0).all();
  double keep_const[4] = {0, 0, 0, 0}, dt_beta[4] = {0, 0, 0, 0};
  if (dac) {
    for (int i = 0; i < 4; ++i) {
      keep_const[i] = 1.0 - dt * s.alpha0[i];
      dt_beta[i] = dt * s.beta[i];
    }
  }
  const int m = iac ? static_cast<int>(s.p0.size()) : 0;
  Vec p_hat = s.p0, force_integral = Vec::Zero(n);
  const Mat K_D = iac ? Mat(s.K_D.asDiagonal()) : Mat();
  const double lambda2_integral = s.lambda2 * s.integral_scale;
  const double keep_integral = 1.0 - dt * s.integral_leak;
  const int n_states = dac ? 4 : iac ? 2 + m : (s.controller >= 4 ? 1 : 0);

  Log log;
  log.q.resize(N + 1, nv);
  log.dq.resize(N + 1, nv);
  log.tau.resize(N + 1, nv);
  for (RowMat* a : {&log.x, &log.dx, &log.x_t, &log.dx_t, &log.f_measured}) a->resize(N + 1, n);
  log.f_e.resize(N + 1);
  log.f_friction.resize(s.has_wall && !s.wall_plain ? N + 1 : 0);
  SensorChain sensor(s);
  ActuatorChain actuator(s);
  log.tau_applied.resize(actuator.empty() ? 0 : N + 1, nv);
  // Redundant arms (simulation/... null_space, singularity: damped).
  const bool general = s.has_null_space || s.singularity_damping != 0.0;
  const double lam_ds = s.singularity_damping;
  log.states.resize(N + 1, n_states);
  log.controller_seconds.resize(N + 1);
  log.last = N;

  // Outer loop (outer_loop.py HybridImpedance).
  const Vec M_inv = s.M_d.cwiseInverse();
  const Mat S = s.selection;
  const Mat I_minus_S = Mat::Identity(n, n) - S;
  Vec x_t(n), dx_t(n);

  Vec q = s.q0, dq = s.dq0;
  Vec x(n), dx(n), f_task(n), tau(nv);
  Mat J(n, nv), dJ(n, nv);
  Vec3 f_env;
  for (int k = 0; k <= N; ++k) {
    if (k % 1000 == 999 && interrupted && interrupted()) {
      log.code = kInterrupted;
      log.last = k - 1;
      log.step = k;
      break;
    }
    // 1. sample: the true contact force (eq. 3), the sensor, the task kinematics.
    const double fn = plant.contact(plant.at_sample(k), q, dq, f_env);
    if (log.f_friction.size() > 0) log.f_friction[k] = (f_env + fn * plant.normal).norm();
    const Vec3 f_meas = sensor.measure(k, f_env);
    f_task.setZero();
    for (int i = 0; i < nl; ++i) f_task[i] = f_meas[model_spec.lin_rows[i]];
    robot.kinematics(q, dq, x, J, dJ);
    if (s.min_singular_value > 0.0 && may_be_singular(J, s.min_singular_value)) {
      const double sigma_min = Eigen::JacobiSVD<Mat>(J).singularValues().minCoeff();
      if (sigma_min < s.min_singular_value) {
        log.code = kSingular;
        log.last = k - 1;
        log.step = k;
        log.value = sigma_min;
        log.q_stop = q;
        break;
      }
    }
    dx = J * dq;
    // 2. outer loop, eqs. 4–7 (HybridImpedance.step).
    if (k == 0) {
      x_t = x;
      dx_t = dx;
    }
    const Vec x_d = s.x_d.row(k).transpose(), dx_d = s.dx_d.row(k).transpose();
    const Vec ddx_d = s.ddx_d.row(k).transpose();
    const Vec f_d = s.f_d[k] * s.push_direction;  // [N], (n,)
    const Vec ddx_tf = M_inv.cwiseProduct(Vec((-s.B_d).cwiseProduct(dx) + f_d - f_task));  // eq. 5
    const Vec ddx_ti =
        ddx_d + M_inv.cwiseProduct(Vec(s.B_d.cwiseProduct(dx_d - dx) +
                                       s.K_d.cwiseProduct(robot.difference(x_d, x)) - f_task));  // eq. 7
    const Vec ddx_t = S * ddx_tf + I_minus_S * ddx_ti;
    log.x_t.row(k) = x_t.transpose();
    log.dx_t.row(k) = dx_t.transpose();
    const Vec tx = x_t, tdx = dx_t;  // the target of this period
    dx_t = dx_t + dt * ddx_t;
    x_t = x_t + dt * dx_t;

    // 3. inner controller.
    const auto c0 = clock::now();
    if (dac) {  // eqs. 8–14
      const double lam = s.Lambda;
      const Vec e = robot.difference(tx, x);
      const Vec de = tdx - dx;
      const Vec sigma = de + lam * e;      // eq. 8 [m/s]
      const Vec dx_r = tdx + lam * e;      // eq. 9 [m/s]
      const Vec ddx_r = ddx_t + lam * de;  // [m/s²]
      const Vec f_c = A * ddx_r + B * dx_r + f_a + f_task + (K1 + K_a) * sigma;  // eq. 10 [N]
      tau = J.transpose() * f_c;  // [N·m]
      if (s.has_null_space) {  // τ += Nᵀ τ₀, N from the Moore–Penrose inverse (no model)
        const Vec tau0 = s.null_stiffness.cwiseProduct(s.posture - q) -
                         s.null_damping.cwiseProduct(dq);  // τ₀ [N·m]
        tau = tau + moore_penrose_null(J, lam_ds).transpose() * tau0;
      }
      double keep[4];
      if (alpha_constant) {
        for (int i = 0; i < 4; ++i) keep[i] = keep_const[i];
      } else {
        const double speed = std::sqrt(dx.dot(dx));  // ‖ẋ‖ [m/s]
        for (int i = 0; i < 4; ++i) keep[i] = 1.0 - dt * (s.alpha0[i] + s.alpha1[i] * speed);
      }
      f_a = keep[0] * f_a + dt_beta[0] * sigma;  // eq. 11
      A = keep[1] * A + dt_beta[1] * (sigma * ddx_r.transpose());  // eq. 12
      B = keep[2] * B + dt_beta[2] * (sigma * dx_r.transpose());  // eq. 13
      K_a = keep[3] * K_a + dt_beta[3] * (sigma * sigma.transpose());  // eq. 14
    } else if (iac) {  // eqs. 15–23
      const Vec dx_err = robot.difference(tx, x);
      const Vec ddx_err = tdx - dx;
      const Vec df = S * (f_d - f_task);  // Δf [N]
      const Vec dx_r = tdx + s.lambda1 * dx_err + lambda2_integral * force_integral;  // eq. 20
      const Vec ddx_r = ddx_t + s.lambda1 * ddx_err + s.lambda2 * df;                 // eq. 21
      Vec dq_r, ddq_r, null_damping;
      if (!general) {
        const Mat J_inv = J.inverse();
        dq_r = J_inv * dx_r;                  // [rad/s]
        ddq_r = J_inv * (ddx_r - dJ * dq_r);  // [rad/s²]
      } else {  // J⁺ᴹ of the believed model, exact q̈_r (iac.py, "Redundant arms")
        const Mat M = robot.mass_matrix(q);
        const Mat C = robot.coriolis_matrix(q, dq);
        const Mat M_dot = C + C.transpose();
        const Projection P = dynamically_consistent(J, M, &dJ, &M_dot, lam_ds);
        dq_r = P.inverse * dx_r;
        ddq_r = P.inverse_dot * dx_r + P.inverse * ddx_r;
        if (s.has_null_space) {
          const Vec rate = s.null_stiffness.cwiseQuotient(s.null_damping);  // K_n / D_n [1/s]
          const Vec dq_n = rate.cwiseProduct(s.posture - q);                 // [rad/s]
          const Vec ddq_n = -rate.cwiseProduct(dq);                          // [rad/s²]
          dq_r = dq_r + P.null * dq_n;
          ddq_r = ddq_r + P.null_dot * dq_n + P.null * ddq_n;
          null_damping = P.null.transpose() * s.null_damping.cwiseProduct(P.null * (dq_r - dq));
        }
      }
      Mat W(nv, m);
      if (s.regressor == 0) {  // the paper's 5-parameter set
        const auto mi = s.map_inertial.cols();
        W.leftCols(mi) = robot.inertial_regressor(q, dq, dq_r, ddq_r) * s.map_inertial;
        W.rightCols(s.map_gravity.cols()) = robot.gravity_regressor(q) * s.map_gravity;
      } else {  // base parameters
        Mat Y = robot.inertial_regressor(q, dq, dq_r, ddq_r);
        Y += robot.gravity_regressor(q);
        for (int c = 0; c < m; ++c) W.col(c) = Y.col(s.columns[c]);
      }
      const Vec sv = dq_r - dq;  // q̇_r − q̇ [rad/s]
      Vec damping;
      if (s.kd_space == 0) damping = J.transpose() * (K_D * (J * sv));       // Jᵀ K_D J
      else if (s.kd_space == 1) damping = K_D * (J.transpose() * (J * sv));  // as printed
      else damping = K_D * sv;                                                // per joint
      if (null_damping.size() > 0) damping = damping + null_damping;  // Nᵀ D_n N (q̇_r − q̇)
      tau = W * p_hat + damping + J.transpose() * f_task;  // eq. 22
      if (s.adapt) p_hat = p_hat + dt * s.gamma_inv.cwiseProduct(W.transpose() * sv);  // eq. 23
      if (s.integral_hold_below > 0.0 && (S * f_task).norm() <= s.integral_hold_below) {
        // no contact measured: hold ∫Δf
      } else if (s.integral_leak == 0.0) {
        force_integral = force_integral + dt * df;
      } else {
        force_integral = keep_integral * force_integral + dt * df;
      }
    } else if (s.controller == 3) {  // impedance.py: τ = g + Jᵀ(K e + D ė [+ f_d]) [+ C q̇]
      const Vec e = robot.difference(x_d, x);
      Vec f = s.K_task.cwiseProduct(e) + s.D_task.cwiseProduct(dx_d - dx);  // [N | N·m]
      if (s.force_feedforward) f = f + f_d;
      tau = robot.gravity_torque(q) + J.transpose() * f;
      if (s.coriolis) tau = tau + robot.coriolis_matrix(q, dq) * dq;
    } else if (s.controller == 4) {  // admittance.py: x_r = x_d + x_a, IK, joint PD + g
      const Vec x_r = x_d + x_a, dx_r = dx_d + dx_a;
      Vec x_qr(n);
      Mat J_r(n, nv), dJ_r(n, nv);
      robot.kinematics(q_r, Vec::Zero(nv), x_qr, J_r, dJ_r);
      const Vec correction = s.ik_gain * robot.difference(x_r, x_qr);
      const Vec dq_r = J_r.partialPivLu().solve(Vec(dx_r + correction));  // [rad/s]
      tau = s.Kp_joint.cwiseProduct(q_r - q) + s.Kv_joint.cwiseProduct(dq_r - dq);
      tau = tau + robot.gravity_torque(q);
      q_r = q_r + dt * dq_r;
      const Vec force_error = f_d - f_task;  // held over the period
      for (int i = 0; i < n; ++i) {  // z⁺ = Φ z + Γ u, exact for u held
        const auto z = s.admittance_zoh.row(i);
        const double xa = z[0] * x_a[i] + z[1] * dx_a[i] + z[4] * force_error[i];
        const double dxa = z[2] * x_a[i] + z[3] * dx_a[i] + z[5] * force_error[i];
        x_a[i] = xa;
        dx_a[i] = dxa;
      }
    } else if (s.controller == 5) {  // parallel.py: x_F = K_F Δf + K_I ∫Δf, inverse dynamics
      const Vec df = f_d - f_task;
      const Vec x_F = s.KF * df + s.KI * zoo_integral;  // [m]
      const Vec e = robot.difference(x_d, x) + x_F;
      const Vec a = ddx_d + s.Kd.cwiseProduct(dx_d - dx) + s.Kp.cwiseProduct(e);
      const Vec ddq = J.partialPivLu().solve(Vec(a - dJ * dq));
      zoo_integral = zoo_integral + dt * df;
      tau = robot.rnea(q, dq, ddq) + J.transpose() * f_task;
    } else if (s.controller == 6) {  // hybrid.py: Raibert–Craig with Λ of the believed model
      const Mat P = Mat::Identity(n, n) - S;
      const Vec e = robot.difference(x_d, x);
      const Vec a_p = P * (ddx_d + s.Kd.cwiseProduct(dx_d - dx) + s.Kp.cwiseProduct(e));
      const Vec df = f_d - f_task;
      const Vec f_c = S * (f_d + s.KF * df + s.KI * zoo_integral);
      const Mat M = robot.mass_matrix(q);
      const Mat Lam = Mat(J * M.partialPivLu().solve(Mat(J.transpose()))).inverse();  // Λ [kg]
      const Vec a = a_p - s.Kv_force * (S * dx) - dJ * dq;
      tau = J.transpose() * (Lam * a + f_c);
      tau = tau + robot.coriolis_matrix(q, dq) * dq;
      zoo_integral = zoo_integral + dt * (S * df);
      tau = tau + robot.gravity_torque(q);
    } else if (s.controller == 7) {  // seraji_colbert.py: the reference shifts by k_p Δf + k_i ∫Δf
      const Vec df = S * (f_d - f_task);
      const Vec shift = s.KF * df + s.KI * zoo_integral;  // r − x_d [m]
      const Vec e = robot.difference(x_d, x) + shift;
      const Vec f = s.K_task.cwiseProduct(e) + s.D_task.cwiseProduct(dx_d - dx);  // [N]
      tau = robot.gravity_torque(q) + J.transpose() * f;
      tau = tau + robot.coriolis_matrix(q, dq) * dq;
      zoo_integral = zoo_integral + dt * df;
    } else {  // baseline: resolved-acceleration inverse dynamics
      const Vec e = robot.difference(tx, x);
      const Vec a = ddx_t + s.Kv.cwiseProduct(tdx - dx) + s.Kp.cwiseProduct(e);
      Vec ddq;
      if (!general) {
        ddq = J.partialPivLu().solve(Vec(a - dJ * dq));
      } else {  // J⁺ᴹ and the posture torque through N M⁻¹ (baseline.py, Khatib)
        const Mat M = robot.mass_matrix(q);
        const Projection P = dynamically_consistent(J, M, nullptr, nullptr, lam_ds);
        ddq = P.inverse * (a - dJ * dq);
        if (s.has_null_space) {
          const Vec tau0 = s.null_stiffness.cwiseProduct(s.posture - q) -
                           s.null_damping.cwiseProduct(dq);  // τ₀ [N·m]
          ddq = ddq + P.null * M.partialPivLu().solve(tau0);
        }
      }
      tau = robot.rnea(q, dq, ddq) + J.transpose() * f_task;
    }
    log.controller_seconds[k] = std::chrono::duration<double>(clock::now() - c0).count();
    Vec tau_applied = tau;  // [N·m], (nv,)
    if (!actuator.empty()) {
      tau_applied = actuator.apply(tau);
      log.tau_applied.row(k) = tau_applied.transpose();
    }

    log.q.row(k) = q.transpose();
    log.dq.row(k) = dq.transpose();
    log.tau.row(k) = tau.transpose();
    log.x.row(k) = x.transpose();
    log.dx.row(k) = dx.transpose();
    log.f_measured.row(k) = f_task.transpose();
    log.f_e[k] = fn;
    if (dac) {
      log.states(k, 0) = f_a.norm();
      log.states(k, 1) = frobenius(A);
      log.states(k, 2) = frobenius(B);
      log.states(k, 3) = frobenius(K_a);
    } else if (iac) {
      log.states(k, 0) = (p_hat - s.p0).norm();
      log.states(k, 1) = force_integral.norm();
      for (int i = 0; i < m; ++i) log.states(k, 2 + i) = p_hat[i];
    } else if (s.controller == 4) {
      log.states(k, 0) = x_a.norm();
    } else if (s.controller == 5 || s.controller == 6) {
      log.states(k, 0) = zoo_integral.norm();
    } else if (s.controller == 7) {
      log.states(k, 0) = (s.KI * zoo_integral).norm();
    }

    if (k == N) break;
    // Divergence checks, in the Python engine's order ("not (x <= bound)" catches NaN too):
    // stop at period k when `values` are not finite or one exceeds `bound` (the largest one).
    const auto exceeds = [&](bool finite, const Vec& values, double bound, int nan_code,
                             int bound_code) {
      if (finite && values.cwiseAbs().maxCoeff() <= bound) return false;
      log.step = k;
      log.last = k;
      log.code = nan_code;
      if (finite) {
        Eigen::Index j;
        values.cwiseAbs().maxCoeff(&j);
        log.code = bound_code;
        log.joint = static_cast<int>(j);
        log.value = values[j];
      }
      return true;
    };
    if (exceeds(tau.allFinite(), tau, s.max_torque, kTorqueNonFinite, kTorqueBound)) break;
    // 4. plant: RK4 over T_s with τ held (zero-order hold).
    plant.step(k, q, dq, tau_applied);
    const bool finite = q.allFinite() && dq.allFinite();
    if (exceeds(finite, dq, s.max_joint_speed, kStateNonFinite, kSpeedBound)) break;
    if (s.check_limits) {
      int out = -1;
      for (int j = 0; j < nv && out < 0; ++j) {
        if (s.limited[j] && (q[j] < s.lower[j] - 1e-9 || q[j] > s.upper[j] + 1e-9)) out = j;
      }
      if (out >= 0) {
        log.code = kJointLimit;
        log.step = k;
        log.last = k;
        log.joint = out;
        log.value = q[out];
        log.q_stop = q;
        break;
      }
    }
  }
  log.loop_seconds = std::chrono::duration<double>(clock::now() - loop_start).count();
  return log;
}

Probe probe(const RobotSpec& spec, const Vec& q, const Vec& dq, const Vec& tau) {
  const int nv = validate(spec, "robot");
  require_size(q.size(), nv, "q");
  require_size(dq.size(), nv, "dq");
  require_size(tau.size(), nv, "tau");
  Robot robot(spec);
  Probe out;
  const Settings none;  // no wall: the plant is the bare arm
  Plant plant(spec, none);
  out.aba = plant.aba(q, dq, tau);
  out.rnea = robot.rnea(q, dq, tau);
  Vec x(robot.n);
  Mat J(robot.n, robot.nv), dJ(robot.n, robot.nv);
  robot.kinematics(q, dq, x, J, dJ);
  out.position = x;
  out.jacobian = J;
  out.jacobian_dot = dJ;
  out.regressor = robot.inertial_regressor(q, dq, dq, tau) + robot.gravity_regressor(q);
  return out;
}

}  // namespace impedance_lab

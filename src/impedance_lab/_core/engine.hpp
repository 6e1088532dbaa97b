// The compiled closed loop of impedance_lab: the same experiment as the Python engine
// (impedance_lab/simulation/simulator.py, the readable specification), in C++ over Pinocchio.
//
// Everything arrives validated from Python (impedance_lab/simulation/compiled.py): shapes,
// finiteness and the choice of built-in parts are checked there, never here. Profiles that are
// functions of time (x_d(t), f_d(t), K_e(t)) and the sensor noise arrive tabulated, so any
// profile plug-in, including a user's, runs on this engine unchanged.
//
// Units are SI throughout: [m], [rad], [s], [N], [N·m], [kg].
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace impedance_lab {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IVec = Eigen::VectorXi;

// Joint kinds a RobotSpec may hold (each with nq == nv == 1).
enum JointKind : int {
  kRX = 0, kRY = 1, kRZ = 2, kPX = 3, kPY = 4, kPZ = 5,
  kRevoluteUnaligned = 6, kPrismaticUnaligned = 7
};

// A fixed-base arm, joint by joint, exactly as the Python pinocchio.Model holds it.
struct RobotSpec {
  IVec parents;          // parent joint of joint j = 1..nj (0: the universe), (nj,)
  IVec kinds;            // JointKind of each joint, (nj,)
  RowMat axes;           // axis of the unaligned kinds [-], (nj, 3)
  RowMat rotations;      // joint placement rotations, stacked, (3 nj, 3)
  RowMat translations;   // joint placement translations [m], (nj, 3)
  Vec masses;            // body masses [kg], (nj,)
  RowMat levers;         // centres of mass in the joint frame [m], (nj, 3)
  RowMat inertias;       // rotational inertia about the centre of mass [kg·m²], (3 nj, 3)
  Vec armature;          // rotor inertia added to M's diagonal [kg·m²], (nv,)
  Vec gravity;           // gravity in the world [m/s²], (3,)
  int tool_joint = 0;    // parent joint of the tool frame
  RowMat tool_rotation;  // tool frame placement in its parent joint, (3, 3)
  Vec tool_translation;  // [m], (3,)
  IVec lin_rows;         // task rows among x y z (indices 0..2)
  IVec ang_rows;         // task rows among rx ry rz (indices 0..2)
  RowMat rotation_reference;  // R_ref: rotational coordinates are log(R R_refᵀ), (3, 3)
};

// One run: the loop of simulator.py, its tables and its bounds.
struct Settings {
  int steps = 0;          // N control periods (N + 1 samples)
  double dt = 0.0;        // T_s [s]
  int substeps = 1;       // RK4 steps per period
  // initial state
  Vec q0, dq0;            // [rad], [rad/s], (nv,)
  // wall (eq. 3), plain: fixed, flat, frictionless
  bool has_wall = false;
  Vec normal;             // outward unit normal n, (3,)
  double offset = 0.0;    // n·point [m]
  double wall_damping = 0.0;  // B_e [N·s/m]
  Vec stiffness_sample;   // K_e(k T_s) [N/m], (N + 1,)
  RowMat stiffness_stage; // K_e at the RK4 stage times t_i, t_i + h/2, t_i + h [N/m], (N·substeps, 3)
  // the general wall (environment/wall.py): moving, stepped, with friction
  bool wall_plain = true;  // fixed, flat, frictionless: the fast path
  Vec point;               // a point of the surface [m], (3,)
  double friction = 0.0;   // Coulomb μ [-]
  double slip_speed = 1e-3;  // v_s of the regularized friction law [m/s]
  RowMat retreat_sample;   // (r, ṙ) at the samples [m, m/s], (N + 1, 2)
  RowMat retreat_stage;    // (r, ṙ) at the three stage times [m, m/s], (N·substeps, 6)
  RowMat feature_along;    // surface features: unit tangent, (F, 3)
  Vec feature_start, feature_end;  // band along the tangent [m], (F,)
  Vec feature_depth;       // extra depth [m]; NaN: a gap (no surface), (F,)
  // joint friction of the plant: τ_f = −b q̇ − τ_c q̇ / sqrt(q̇² + ω_s²)
  bool has_joint_friction = false;
  Vec friction_viscous, friction_coulomb;  // [N·m·s/rad], [N·m], (nv,)
  double friction_slip_speed = 0.0;        // [rad/s]
  // sensor (environment/sensors): stages applied in order to the true force f_e, (3,)
  IVec sensor_kinds;      // SensorKind of each stage, (S,)
  RowMat sensor_params;   // per stage, (S, 3): gaussian (σ ≠ 0, 0, 0); bias b [N]; lowpass
                          // (a, 0, 0); delay (d, 0, 0); dropout (p, 0, 0); quantization
                          // (q [N], 0, 0); saturation (limit [N], 0, 0)
  RowMat sensor_noise;    // the Gaussian stages' noise, stacked in stage order [N], (G (N + 1), 3)
  RowMat sensor_uniform;  // the dropout stages' uniform draws, in stage order, (D, N + 1)
  // actuators (actuators/): stages applied in order to the commanded τ, (nv,)
  IVec actuator_kinds;    // ActuatorKind of each stage, (A,)
  RowMat actuator_params; // per stage, (A, nv): saturation τ_max [N·m]; rate_limit ρ [N·m/s];
                          // delay (d, …)
  // task tables
  RowMat x_d, dx_d, ddx_d;  // desired motion [m | rad] and its rates, (N + 1, n)
  Vec f_d;                  // desired normal force [N], (N + 1,)
  Vec push_direction;       // d, direction of f_e in task coordinates, (n,)
  // outer loop (eqs. 4–7)
  Vec M_d, B_d, K_d;        // (n,)
  RowMat selection;         // S, (n, n)
  // inner controller
  int controller = 0;       // 0 dac, 1 iac, 2 baseline, 3 impedance, 4 admittance, 5 parallel,
                            // 6 hybrid, 7 seraji_colbert (controllers/*.py)
  // DAC (eqs. 8–14)
  Vec K1;                   // diag K₁ [N·s/m], (n,)
  double Lambda = 0.0;      // Λ [1/s]
  Vec alpha0, alpha1, beta; // (4,) each
  // IAC (eqs. 15–23)
  int regressor = 0;        // 0 paper: [Y_i R_i | Y_g R_g];  1 base: (Y_i + Y_g)[:, columns]
  RowMat map_inertial;      // R_i, (10 nb, m_i)
  RowMat map_gravity;       // R_g, (10 nb, m_g)
  IVec columns;             // base parameter columns, (m,)
  Vec K_D;                  // diag K_D, (n,)
  Vec gamma_inv;            // Γ⁻¹ diagonal, (m,)
  Vec p0;                   // p̂(0), (m,)
  double lambda1 = 0.0, lambda2 = 0.0;
  bool adapt = true;
  int kd_space = 0;         // 0 task, 1 paper, 2 joint
  double integral_scale = 1.0, integral_leak = 0.0, integral_hold_below = 0.0;
  // baseline
  Vec Kp, Kv;               // (n,)
  // the classic controllers (controllers/impedance.py … seraji_colbert.py)
  Vec K_task, D_task;       // impedance, seraji_colbert: K [N/m | N·m/rad], D [N·s/m | N·m·s/rad], (n,)
  bool coriolis = true, force_feedforward = true;  // impedance
  Vec Kd;                   // parallel, hybrid: K_d [1/s], (n,) (their K_p is Kp)
  double KF = 0.0, KI = 0.0;  // parallel, hybrid: K_F, K_I; seraji_colbert: k_p, k_i
  double Kv_force = 0.0;    // hybrid: K_v on the force axes [1/s]
  Vec Kp_joint, Kv_joint;   // admittance: inner joint PD [N·m/rad], [N·m·s/rad], (nv,)
  RowMat admittance_zoh;    // admittance: per axis (Φ₀₀, Φ₀₁, Φ₁₀, Φ₁₁, Γ₀, Γ₁), (n, 6)
  double ik_gain = 0.0;     // admittance: k_ik [1/s]
  // redundant arms: the null-space posture task and damped least squares
  bool has_null_space = false;
  Vec posture, null_stiffness, null_damping;  // q₀ [rad], K_n [N·m/rad], D_n [N·m·s/rad], (nv,)
  double singularity_damping = 0.0;           // λ of damped least squares [m] (0: exact)
  // divergence bounds
  double max_joint_speed = 50.0, max_torque = 1e5, min_singular_value = 1e-3;
  bool check_limits = false;
  Vec lower, upper;         // joint limits [rad]
  IVec limited;             // 1 where a joint has a usable range, (nv,)
};

enum SensorKind : int {
  kGaussian = 0, kBias = 1, kLowPass = 2, kDelay = 3, kDropout = 4, kQuantization = 5,
  kSaturation = 6
};
enum ActuatorKind : int { kTorqueSaturation = 0, kRateLimit = 1, kCommandDelay = 2 };

// Why a run ended.
enum StopCode : int {
  kOk = 0, kSingular = 1, kTorqueNonFinite = 2, kTorqueBound = 3,
  kStateNonFinite = 4, kSpeedBound = 5, kJointLimit = 6, kInterrupted = 7
};

// The log of one run, one row per sample k = 0 … last (the arrays are N + 1 long; rows after
// `last` are unused), and how it ended.
struct Log {
  RowMat q, dq, tau;                  // (N + 1, nv)
  RowMat tau_applied;                 // what the actuators applied, (N + 1, nv) (0 rows: ideal)
  RowMat x, dx, x_t, dx_t, f_measured;  // (N + 1, n)
  Vec f_e;                            // true normal force [N], (N + 1,)
  Vec f_friction;                     // |friction force| of a rough wall [N], (N + 1,)
  RowMat states;                      // controller state norms, (N + 1, n_states)
  Vec controller_seconds;             // wall time of each controller call [s], (N + 1,)
  int code = kOk;                     // StopCode
  int last = 0;                       // index of the last sample kept
  int step = 0;                       // the period in which the run stopped
  int joint = -1;                     // the joint that hit a bound
  double value = 0.0;                 // the torque, speed or σ_min that was out of bounds
  Vec q_stop;                         // q when the run stopped (the state not logged)
  double loop_seconds = 0.0;          // wall time of the loop alone [s]
};

// Runs the experiment. `plant` is the simulated arm, `model` the one the controller believes.
// `interrupted` is asked every 1000 periods whether to stop (a signal such as Ctrl-C arrived);
// the run then ends with code kInterrupted.
Log simulate(const RobotSpec& plant, const RobotSpec& model, const Settings& s,
             const std::function<bool()>& interrupted);

// Single-call probes of the compiled robot, for the tests (model transfer and kinematics).
struct Probe {
  Vec aba;            // q̈ = ABA(q, q̇, τ) [rad/s²]
  Vec rnea;           // RNEA(q, q̇, q̈ = τ) [N·m]
  RowMat jacobian;    // task J, (n, nv)
  RowMat jacobian_dot;  // task J̇, (n, nv)
  Vec position;       // task x, (n,)
  RowMat regressor;   // Slotine–Li joint-torque regressor at (q, q̇, q̇_r = q̇, q̈_r = τ), (nv, 10 nb)
};
Probe probe(const RobotSpec& robot, const Vec& q, const Vec& dq, const Vec& tau);

}  // namespace impedance_lab

# The paper's experiment (Baptista & Sa da Costa, Section 5), as specified on the docs page
# "The paper's experiment" (docs/experiment.md). Values marked "reconstruction" are not stated in the paper.
name: paper
description: 2-DOF planar PUMA 560 pressing on a wall of time-varying stiffness (eq. 24)

robot:
  urdf: ../../urdf/puma560_planar.urdf   # m1 = 15.91 kg, m2 = 11.36 kg, l1 = l2 = 0.432 m; uniform rods (reconstruction)
  tool_frame: tool                       # at the tip of link 2 (reconstruction)
  task_axes: [x, y]
  gravity: [0.0, -9.81, 0.0]             # vertical plane, gravity along world -y

initial_state:
  q: [-1.5707963267948966, 1.5707963267948966]   # link 1 down, link 2 towards the wall (reconstruction)
  dq: [0.0, 0.0]

environment:
  wall:
    point: [0.432, 0.0, 0.0]             # x_e = 0.432 m (paper)
    normal: [-1.0, 0.0, 0.0]             # outward normal; the robot pushes along +x
  stiffness:
    kind: paper                          # eq. 24: 10000 + 1000 sin(pi t/2) for t < 2 s, then 10000 e^(-0.25 (t-2)) N/m
  damping: 5.0                           # B_e [N s/m] (paper)
  sensor:
    noise_std: 0.0                       # exact measurements (reconstruction)

task:
  duration: 3.0                          # T [s] (reconstruction)
  position:
    kind: cycloidal                      # s(t) = t/T - sin(2 pi t/T)/(2 pi) (reconstruction of "cycloidal")
    start: [0.432, -0.432]               # p1 (paper)
    goal: [0.432, 0.432]                 # p2 (paper)
  force:
    kind: cycloidal
    magnitude: 50.0                      # F [N] (reconstruction: the paper gives no magnitude)

impedance:                               # eqs. 4-7
  M_d: [2.5, 2.5]                        # [kg] (paper)
  K_d: [250.0, 250.0]                    # [N/m] (paper)
  B_d: critical                          # 2 sqrt(M_d K_d) = 50 N s/m (paper: "critical damping")

simulation:
  dt: 0.001                              # T_s [s]; each run file sets its own
  substeps: 1                            # RK4 at T_s with zero-order hold (paper)
  max_joint_speed: 50.0                  # divergence bound [rad/s]
  max_torque: 100000.0                   # divergence bound [N m]
  min_singular_value: 0.001              # of J [m/rad]

# The plant's unstated details, DAC and IAC alike, at T_s = 1 and 2 ms (zip row 0 is ours: no
# joint friction, one RK4 step per period): viscous joint friction b (N m s/rad), Coulomb
# friction (N m), RK4 steps per control period. `python -m impedance_lab.studies.reconstruction`.
description: Plant choices (joint friction, RK4 substeps) at 1 and 2 ms
configs: [paper/dac_1ms, paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
zip:
  robot.joint_friction.viscous: [0.0, 0.1, 0.3, 1.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  robot.joint_friction.coulomb: [0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 1.0, 3.0, 0.0, 0.0, 0.0]
  simulation.substeps: [1, 1, 1, 1, 1, 1, 1, 1, 2, 4, 10]

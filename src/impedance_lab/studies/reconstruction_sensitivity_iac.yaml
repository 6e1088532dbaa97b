# The IAC's own reconstructed terms, one at a time, T_s = 1 ms: lambda2 and how eq. 20 weighs
# the force integral, Gamma, and where K_D acts in eq. 22 (task space J^T K_D J, our choice;
# K_D J^T J as printed; K_D on the joint velocity error). Compare with the DAC default of
# reconstruction_sensitivity. Variants: default; lambda2 = 0.05; lambda2 = 0.5; no integral in eq. 20; integral x2; Gamma x0.1; Gamma x10; K_D in joint space; K_D as printed (K_D J^T J)
description: IAC reconstructed terms vs its force SSE
configs: [paper/iac_1ms]
zip:
  controller.lambda2: [0.15, 0.05, 0.5, 0.15, 0.15, 0.15, 0.15, 0.15, 0.15]
  controller.integral_scale: [1.0, 1.0, 1.0, 0.0, 2.0, 1.0, 1.0, 1.0, 1.0]
  controller.gamma:
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.002, 0.002, 0.002, 0.0002, 0.0002]
  - [0.2, 0.2, 0.2, 0.02, 0.02]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  - [0.02, 0.02, 0.02, 0.002, 0.002]
  controller.kd_space: [task, task, task, task, task, task, task, joint, paper]

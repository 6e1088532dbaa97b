# IAC on the Jaco2's 38 base parameters (identified from Pinocchio's regressor), 20 % low at start.
extends: _base.yaml
name: kinova_table_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 1.0
  # The UR5's K_D = [1500 x3, 5 x3] diverges within 10 ms here (joint 4, then 6): the Jaco2's
  # wrist is light (M_66 = 0.0008 kg m^2, M_44 = 0.03 kg m^2), so K_D / M exceeds the
  # 2 / T_s that a 1 ms period can damp. A third of the translational gain and a tenth of the
  # rotational one keep every joint well damped at T_s = 1 ms.
  K_D: [500.0, 500.0, 500.0, 0.5, 0.5, 0.5]
  lambda1: 30.0
  lambda2: 0.15

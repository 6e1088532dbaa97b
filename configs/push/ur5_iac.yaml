# The IAC (eqs. 15-23, the UR5's 36 base parameters, 20 % low at start) holding the UR5's pose
# under the same sinusoidal push (see _ur5.yaml). In free space S = 0 and f_e = 0, so the
# outer loop's target stays at x_d (eq. 7) and only the inner loop resists the push.
extends: _ur5.yaml
name: push_ur5_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 1.0
  K_D: [1500.0, 1500.0, 1500.0, 5.0, 5.0, 5.0]
  lambda1: 30.0
  lambda2: 0.15

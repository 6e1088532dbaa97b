# Admittance control: the paper's target impedance as the admittance (M = M_d, D = B_d; K = K_d
# along the tangent, 0 along the force), tracked by a joint PD at w_i = 100 rad/s.
extends: _base.yaml
name: zoo_admittance
controller: {kind: admittance, M: [2.5, 2.5], D: [50.0, 50.0], K: [0.0, 250.0], inner_bandwidth: 100.0}

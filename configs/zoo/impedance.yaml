# Cartesian impedance control (Hogan 1985): tangent K = L_yy w_p^2, D = 2 L_yy w_p; normal
# K = L_xx w_n^2 = 1666 N/m, D = 2 L_xx w_n = 333 N s/m (no force loop: f_e = K_e f_d/(K_e + K)).
extends: _base.yaml
name: zoo_impedance
controller: {kind: impedance, K: [1666.0, 3408.0], D: [333.0, 227.2], coriolis: true}

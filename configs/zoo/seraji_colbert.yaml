# Adaptive reference for force tracking (after Seraji & Colbert 1997): the impedance of
# impedance.yaml; the reference moves at k_i (f_d - f_e), k_i = w_n / K_eff = 0.007 m/(N s) with
# K_eff = K K0 / (K + K0) = 1428 N/m (no knowledge of the wall is needed to track).
extends: _base.yaml
name: zoo_seraji_colbert
controller: {kind: seraji_colbert, K: [1666.0, 3408.0], D: [333.0, 227.2], kp: 0.0, ki: 0.007}

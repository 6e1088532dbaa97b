# Hogan's impedance control (tau = g + C qdot + J^T (K e + D edot)) holding the UR5's pose
# under the sinusoidal push at the tool (see _ur5.yaml). Without inertia shaping the tool
# obeys Lambda(q) xddot + D xdot + K x = f(t) for small motions; K = 2000 N/m gives a
# steady deflection amplitude of about 2.5 cm along x.
extends: _ur5.yaml
name: push_ur5_impedance
controller:
  kind: impedance
  K: [2000.0, 2000.0, 2000.0, 50.0, 50.0, 50.0]     # [N/m] x3, [N m/rad] x3
  D: [150.0, 150.0, 150.0, 4.0, 4.0, 4.0]           # [N s/m] x3, [N m s/rad] x3
  coriolis: true

# The paper's task with a 2 kg point mass at the tool that the controller does not know:
# the plant is urdf/puma560_planar.urdf + payload, the controller believes the bare URDF.
extends: _iac.yaml
name: payload_iac_1ms
robot:
  payload: {mass: 2.0, offset: [0.0, 0.0, 0.0]}
controller:
  K_D: [3000.0, 3000.0]   # retuned: with the paper's 1500 the start-up peak is 0.45 mm (t = 37 ms)
simulation:
  dt: 0.001

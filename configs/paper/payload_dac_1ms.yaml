# The paper's task with a 2 kg point mass at the tool that the controller does not know:
# the plant is urdf/puma560_planar.urdf + payload, the controller believes the bare URDF.
extends: _dac.yaml
name: payload_dac_1ms
robot:
  payload: {mass: 2.0, offset: [0.0, 0.0, 0.0]}
simulation:
  dt: 0.001
